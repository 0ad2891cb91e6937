// bench_exec_jitter: release jitter of the wall-clock executive against cyclictest, same machine,
// same run, same load.
//   ours:       WallClockExecutive on one core (CPU --cpu), 1 ms base frame, a 1 kHz task and a
//               500 Hz task (stand-in work of 20 and 50 us). Jitter = the 1 kHz task's start time
//               minus its nominal release, for frames the executive slept into: the wake-up
//               latency after clock_nanosleep(ABSTIME), cyclictest's own quantity. Frames run late
//               to catch up after a stall (the executive never skips) are reported apart, as
//               exec_release_lateness_us_p99.
//   cyclictest: `cyclictest -m -p 80 -i 1000 -a CPU -t 1 -h ...`, the same priority and interval:
//               its latency is the same quantity for a thread that does nothing else.
// A SCHED_OTHER load thread spins on the other CPU throughout. The run alternates --rounds
// segments of ours and cyclictest (--seconds each in total) so both see the same drift of the
// shared host; percentiles are over all samples. RESULT lines last; the ratio is ours / theirs.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/workload.hpp"
#include "labmm/drivers/linux/wall_clock_executive.hpp"

namespace rt = labmm::core::runtime;
namespace lx = labmm::drivers::linux;

namespace {

// When the core's last task of the previous frame ended: tells a frame that followed a sleep
// from one that started at once because the previous frame (or a host stall) ran past it.
struct FrameEnd {
  std::int64_t ns = 0;
};

// The 1 kHz task: records its own start latency into preallocated storage, then works.
// `wakeups` gets only frames that the executive slept into (cyclictest's quantity: cyclictest
// skips missed periods, so a stall gives it one sample); `releases` gets every release (a stall
// gives one late sample per frame caught up, as the executive runs every frame).
class JitterProbeTask final : public rt::CyclicTask {
 public:
  JitterProbeTask(const rt::Clock& clock, rt::Workload& work, FrameEnd& end,
                  std::vector<std::int64_t>& wakeups, std::vector<std::int64_t>& releases)
      : clock_(&clock), work_(&work), end_(&end), wakeups_(&wakeups), releases_(&releases) {}
  void step(const rt::Tick& tick) override {
    const std::int64_t late = clock_->now_ns() - tick.release_ns;
    const bool slept = end_->ns < tick.release_ns;
    if (releases_->size() < releases_->capacity()) releases_->push_back(late);  // never reallocates
    if (slept && wakeups_->size() < wakeups_->capacity()) wakeups_->push_back(late);
    work_->consume_ns(20'000);
    end_->ns = clock_->now_ns();
  }

 private:
  const rt::Clock* clock_;
  rt::Workload* work_;
  FrameEnd* end_;
  std::vector<std::int64_t>* wakeups_;
  std::vector<std::int64_t>* releases_;
};

// The 500 Hz task: 50 us of work, after the probe in its frames.
class WorkTask final : public rt::CyclicTask {
 public:
  WorkTask(const rt::Clock& clock, rt::Workload& work, FrameEnd& end)
      : clock_(&clock), work_(&work), end_(&end) {}
  void step(const rt::Tick&) override {
    work_->consume_ns(50'000);
    end_->ns = clock_->now_ns();
  }

 private:
  const rt::Clock* clock_;
  rt::Workload* work_;
  FrameEnd* end_;
};

struct Percentiles {
  double p50 = 0, p99 = 0, p999 = 0;
};

Percentiles of_samples_us(std::vector<std::int64_t> v) {
  std::sort(v.begin(), v.end());
  auto at = [&v](double q) {
    const auto i =
        std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
    return static_cast<double>(v[i]) / 1e3;
  };
  return {at(0.5), at(0.99), at(0.999)};
}

// Runs cyclictest for `seconds` and adds its per-microsecond histogram to `hist`.
bool run_cyclictest(int cpu, int seconds, std::vector<std::uint64_t>& hist,
                    std::uint64_t& overflows) {
  const std::string cmd = std::string(LABMM_CYCLICTEST_PATH) + " -q -m -p 80 -i 1000 -t 1 -a " +
                          std::to_string(cpu) + " -D " + std::to_string(seconds) + " -h " +
                          std::to_string(hist.size() - 1) + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return false;
  char line[512];
  std::uint64_t total = 0;
  while (std::fgets(line, sizeof line, p) != nullptr) {
    unsigned long long us = 0, count = 0;
    if (line[0] != '#' && std::sscanf(line, "%llu %llu", &us, &count) == 2 && us < hist.size()) {
      hist[us] += count;
      total += count;
    }
    if (std::sscanf(line, "# Histogram Overflows: %llu", &count) == 1) overflows += count;
  }
  const int status = pclose(p);
  if (status != 0 || total == 0) {
    std::fprintf(stderr, "bench_exec_jitter: cyclictest failed (status %d): %s\n", status,
                 cmd.c_str());
    return false;
  }
  return true;
}

Percentiles of_histogram_us(const std::vector<std::uint64_t>& hist, std::uint64_t overflows) {
  std::uint64_t n = overflows;
  for (auto c : hist) n += c;
  auto at = [&](double q) {
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(n));
    std::uint64_t seen = 0;
    for (std::size_t us = 0; us < hist.size(); ++us) {
      seen += hist[us];
      if (seen > rank) return static_cast<double>(us);
    }
    return static_cast<double>(hist.size());  // in the overflow
  };
  return {at(0.5), at(0.99), at(0.999)};
}

}  // namespace

int main(int argc, char** argv) {
  int seconds = 30;
  int rounds = 3;
  int cpu = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seconds")
      seconds = std::atoi(argv[i + 1]);
    else if (a == "--rounds")
      rounds = std::atoi(argv[i + 1]);
    else if (a == "--cpu")
      cpu = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: bench_exec_jitter [--seconds S] [--rounds N] [--cpu C]\n");
      return 2;
    }
  }
  if (seconds < rounds || rounds < 1 || lx::available_cpus() < 2) {
    std::fprintf(stderr, "bench_exec_jitter: needs 2 CPUs, --seconds >= --rounds >= 1\n");
    return 2;
  }
  const int load_cpu = cpu == 0 ? 1 : 0;
  const int segment = seconds / rounds;

  std::atomic<bool> stop_load{false};
  std::thread load([&] {
    lx::RtRequest r;
    r.cpu = load_cpu;
    lx::configure_current_thread(r);
    volatile std::uint64_t x = 0;
    std::vector<std::uint64_t> buf(1 << 20);  // 8 MB: also loads the shared cache and memory bus
    std::size_t i = 0;
    while (!stop_load.load(std::memory_order_relaxed)) {
      buf[i] += x;
      x = x + buf[(i * 64 + 7) % buf.size()];
      i = (i + 4099) % buf.size();
    }
  });

  using P = rt::OverrunPolicy;
  const std::vector<rt::TaskSpec> specs = {{0, "probe_1k", 1000, 200, 20, 0, P::kCount},
                                           {1, "work_500", 2000, 300, 10, 0, P::kCount}};
  rt::TaskTable table(specs, 1000, 1);
  std::vector<std::int64_t> ours;      // wake-up latencies
  std::vector<std::int64_t> releases;  // every release's lateness
  ours.reserve(static_cast<std::size_t>(seconds) * 1000 + 1000);
  releases.reserve(static_cast<std::size_t>(seconds) * 1000 + 1000);
  std::vector<std::uint64_t> theirs(20001, 0);  // 0..20 ms per microsecond, then overflow
  std::uint64_t overflows = 0;
  std::uint64_t misses = 0;
  lx::MonotonicClock clock;
  lx::SpinWorkload work(clock);

  for (int r = 0; r < rounds; ++r) {
    std::fprintf(stderr, "round %d/%d: executive %d s, then cyclictest %d s (load on cpu %d)\n",
                 r + 1, rounds, segment, segment, load_cpu);
    {
      FrameEnd end;
      JitterProbeTask probe(clock, work, end, ours, releases);
      WorkTask other(clock, work, end);
      const std::vector<rt::CyclicTask*> ptrs = {&probe, &other};
      lx::WallClockOptions opt;
      opt.cpu[0] = cpu;
      lx::WallClockExecutive exec(table, ptrs, opt);
      exec.start(static_cast<std::uint64_t>(segment) * 1000);
      exec.join();
      misses += exec.core(0).stats_message(0, 0).tasks[0].deadline_misses;
    }
    if (!run_cyclictest(cpu, segment, theirs, overflows)) {
      stop_load = true;
      load.join();
      return 1;
    }
  }
  stop_load = true;
  load.join();

  const Percentiles a = of_samples_us(ours);
  const Percentiles all = of_samples_us(releases);
  const Percentiles b = of_histogram_us(theirs, overflows);
  std::fprintf(stderr,
               "executive: %zu releases (%zu after a sleep), %llu deadline misses; every release's "
               "lateness p50 %.1f p99 %.1f p99.9 %.1f us; cyclictest overflows %llu\n",
               releases.size(), ours.size(), static_cast<unsigned long long>(misses), all.p50,
               all.p99, all.p999, static_cast<unsigned long long>(overflows));
  std::printf("RESULT exec_jitter_us_p50 %.1f us\n", a.p50);
  std::printf("RESULT exec_jitter_us_p99 %.1f us\n", a.p99);
  std::printf("RESULT exec_jitter_us_p999 %.1f us\n", a.p999);
  std::printf("RESULT exec_release_lateness_us_p99 %.1f us\n", all.p99);
  std::printf("RESULT exec_deadline_misses %llu count\n", static_cast<unsigned long long>(misses));
  std::printf("RESULT cyclictest_jitter_us_p50 %.1f us\n", b.p50);
  std::printf("RESULT cyclictest_jitter_us_p99 %.1f us\n", b.p99);
  std::printf("RESULT cyclictest_jitter_us_p999 %.1f us\n", b.p999);
  std::printf("RESULT exec_jitter_p99_vs_cyclictest %.3f x\n", a.p99 / b.p99);
  return 0;
}
