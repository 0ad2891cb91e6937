// The wall-clock executive for 20 s on two cores with a representative table on a 1 ms base
// frame (a 1 kHz control task, 500 and 100 Hz work on core 0; perception-, planning- and
// mission-like load on core 1). Bounds are loose because this VM is shared: the 1 kHz task misses
// fewer than 0.5 % of its deadlines and never goes 50 ms without running; no frame is skipped.
// A bare sleeper probes the platform around each attempt (platform_wakeup_probe.hpp), so that a
// host holding the VM back is not reported as a late executive, nor a late executive excused.
// And logical execution time across real threads: the cores' exchanges equal the virtual run's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/stand_in_task.hpp"
#include "labmm/core/runtime/virtual_executive.hpp"
#include "labmm/drivers/linux/wall_clock_executive.hpp"
#include "labmm/test/platform_wakeup_probe.hpp"
#include "labmm/test/test_options.hpp"
#include "labmm/test/timing_excuse.hpp"

namespace rt = labmm::core::runtime;
namespace lx = labmm::drivers::linux;

namespace {
struct Attempt {
  rt::TaskStatsEntry control;
  std::uint64_t perception_runs = 0;
};

Attempt run_once(std::uint64_t frames) {
  using P = rt::OverrunPolicy;
  const std::vector<rt::TaskSpec> specs = {
      {0, "control_1k", 1000, 300, 50, 0, P::kHoldSafe},
      {1, "arm_500", 2000, 400, 40, 0, P::kCount},
      {2, "wheels_100", 10000, 600, 30, 0, P::kHoldSafe},
      {3, "perception", 10000, 4000, 50, 1, P::kCount},
      {4, "planning", 20000, 6000, 40, 1, P::kCount},
      {5, "mission", 100000, 2000, 30, 1, P::kCount},
  };
  rt::TaskTable table(specs, 1000, 2);
  lx::MonotonicClock clock;
  lx::SpinWorkload load(clock);
  std::array<rt::HeartbeatTopic, 6> beats;
  // Each stand-in takes a fraction of its budget: core 0 about 10 %, core 1 about 30 %.
  rt::StandInTask control("control_1k", load, 50'000, beats[0]);
  rt::StandInTask arm("arm_500", load, 80'000, beats[1]);
  rt::StandInTask wheels("wheels_100", load, 150'000, beats[2]);
  rt::StandInTask perception("perception", load, 1'500'000, beats[3]);
  rt::StandInTask planning("planning", load, 2'000'000, beats[4]);
  rt::StandInTask mission("mission", load, 500'000, beats[5]);
  const std::vector<rt::CyclicTask*> ptrs = {&control,    &arm,      &wheels,
                                             &perception, &planning, &mission};
  lx::WallClockExecutive exec(table, ptrs);
  exec.start(frames);
  exec.join();
  for (int c = 0; c < 2; ++c) {
    const auto& r = exec.rt_result(c);
    std::printf("core %d: pinned %d fifo %d mlockall %d %s\n", c, r.pinned, r.fifo, r.memory_locked,
                r.warnings.c_str());
  }
  Attempt a;
  a.control = exec.core(0).stats_message(frames, 0).tasks[0];
  a.perception_runs = exec.core(1).stats_message(frames, 0).tasks[0].runs;
  const auto& s = a.control;
  std::printf(
      "control_1k: runs %llu misses %llu (%.4f %%) overruns %llu worst response %.3f ms "
      "p99 %.3f ms worst jitter %.3f ms p99 %.3f ms worst gap %.3f ms\n",
      static_cast<unsigned long long>(s.runs), static_cast<unsigned long long>(s.deadline_misses),
      100.0 * static_cast<double>(s.deadline_misses) / static_cast<double>(s.runs),
      static_cast<unsigned long long>(s.overruns), static_cast<double>(s.worst_response_ns) / 1e6,
      static_cast<double>(s.p99_response_ns) / 1e6,
      static_cast<double>(s.worst_release_jitter_ns) / 1e6,
      static_cast<double>(s.p99_release_jitter_ns) / 1e6,
      static_cast<double>(s.worst_start_gap_ns) / 1e6);
  return a;
}

// The 1-minute load average: on this shared VM, six parallel builds saturate both vCPUs, and the
// host then stops them for up to 100 ms at a time (cyclictest alone sees the same 101 ms maxima),
// which says nothing about the executive. It is read only after the probes have said the
// platform itself missed (see the test).
double load_average() {
  double one = 0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &one) != 1) one = 0;
    std::fclose(f);
  }
  return one;
}

// The 1 kHz task's bound: fewer than 0.5 % of its deadlines missed, never 50 ms without a start.
constexpr double kMissBound = 0.005;
constexpr std::int64_t kMaxStartGapNs = 50'000'000;

bool within_bounds(const Attempt& a, double miss_bound, std::int64_t gap_bound_ns) {
  const double miss_ratio =
      static_cast<double>(a.control.deadline_misses) / static_cast<double>(a.control.runs);
  return miss_ratio < miss_bound && a.control.worst_start_gap_ns < gap_bound_ns;
}
}  // namespace

namespace {
// The 1 kHz task's slack: its deadline (the period) minus its own 50 us of work.
constexpr std::int64_t kControlSlackNs = 950'000;

// The platform's own 1 kHz wake-ups, 5 s before and 5 s after an attempt (printed).
labmm::test::WakeupProbeResult probe(const char* when) {
  const auto r = labmm::test::probe_platform_wakeups(5.0, kControlSlackNs,
                                                     lx::WallClockOptions{}.fifo_priority);
  std::printf(
      "platform %s: a bare 1 kHz FIFO sleeper on CPU 0 woke later than its slack %llu of %llu "
      "times (%.4f %%), worst %.3f ms, p99 %.3f ms\n",
      when, static_cast<unsigned long long>(r.late), static_cast<unsigned long long>(r.wakeups),
      100.0 * r.late_ratio(), static_cast<double>(r.worst_ns) / 1e6,
      static_cast<double>(r.p99_ns) / 1e6);
  return r;
}
}  // namespace

// The bound is the executive's, so each attempt runs between two probes of the platform itself
// (a bare sleeper, nothing of the executive). An attempt out of the strict bound is judged
// against the probes in proportion (timing_excuse.hpp): it may miss the strict ratio plus
// 3 × the bare sleeper's, and go as long without a start as twice the sleeper's worst wake-up
// plus a period; beyond that it fails, however busy the machine. An attempt out of even that
// bound while the sleeper missed at least half the strict ratio is repeated once. Only then,
// with the probes around the second attempt missing too, is a machine whose load average shows
// more than 3 runnable jobs per CPU a skip (printed as one) rather than a failure: the probe is
// consulted first, so a load average never excuses an executive the platform kept on time.
TEST(WallClockExecutive, KeepsTheOneKilohertzTaskOnTime) {
  ASSERT_GE(lx::available_cpus(), 2) << "the timing test needs 2 CPUs";
  const std::uint64_t frames = labmm::test::case_count(20) * 1000;
  const double saturated = 3.0 * lx::available_cpus();
  using labmm::test::TimingExcuse;
  Attempt a;
  double miss_bound = kMissBound;
  std::int64_t gap_bound_ns = kMaxStartGapNs;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    const double load_before = load_average();
    const auto before = probe("before");
    a = run_once(frames);
    miss_bound = kMissBound;
    gap_bound_ns = kMaxStartGapNs;
    if (within_bounds(a, miss_bound, gap_bound_ns)) break;
    const auto after = probe("after");
    const auto platform = labmm::test::merge(before, after);
    miss_bound = TimingExcuse::miss_bound(kMissBound, platform);
    gap_bound_ns = TimingExcuse::gap_bound_ns(kMaxStartGapNs, 1'000'000, platform);
    std::printf(
        "attempt %d out of the strict bound; in proportion to the platform: misses < %.4f %%, "
        "start gap < %.3f ms\n",
        attempt, 100.0 * miss_bound, static_cast<double>(gap_bound_ns) / 1e6);
    if (within_bounds(a, miss_bound, gap_bound_ns)) break;
    const bool platform_misses = platform.late_ratio() >= kMissBound / 2;
    if (!platform_misses) break;  // the platform kept time: the attempt's figures stand
    if (attempt == 2) {
      const double load = std::max(load_before, load_average());
      if (load > saturated) {
        GTEST_SKIP() << "the executive missed beyond its platform-proportional bound while the "
                     << "bare sleeper missed " << 100.0 * platform.late_ratio()
                     << " % and the machine was saturated (load average " << load << " > "
                     << saturated << "): the bound would measure the other jobs";
      }
      break;
    }
    std::printf("attempt 1 out of bounds while the platform missed too; retrying once\n");
  }
  EXPECT_EQ(a.control.runs, frames);  // late frames run late; none is skipped
  EXPECT_EQ(a.perception_runs, frames / 10);
  EXPECT_LT(static_cast<double>(a.control.deadline_misses) / static_cast<double>(a.control.runs),
            miss_bound);
  EXPECT_LT(a.control.worst_start_gap_ns, gap_bound_ns);
}

namespace {
struct Count {
  std::uint64_t run = 0;
};
// 64 values of history: a reader may lag its writer by up to 63 frames (a host stall).
using CountTopic = rt::Latest<Count, 64>;

struct Record {
  std::uint64_t frame;
  int id;
  std::int64_t seen;  // run number read from the other core's topic (LET), -1 if none
  // Not compared: what the other core had published when this read began (its generation), and
  // whether the read found the history exhausted. They tell a late writer from a wrong read.
  std::uint64_t published = 0;
  bool history_exhausted = false;
  bool operator==(const Record& o) const {
    return frame == o.frame && id == o.id && seen == o.seen;
  }
};

// Publishes its run number and records what it reads from the other core's topic.
class PingTask final : public rt::CyclicTask {
 public:
  PingTask(int id, CountTopic& out, const CountTopic& in, std::vector<Record>& log)
      : id_(id), out_(out, out.name()), in_topic_(&in), in_(in), log_(&log) {}
  void step(const rt::Tick& tick) override {
    Count c;
    // Read before the copy: a publication after it can only make the copy right, never wrong.
    const std::uint64_t published = in_topic_->generation();
    const std::uint64_t exhausted_before = in_.history_misses();
    const bool got = in_.read(tick, c);
    if (log_->size() < log_->capacity()) {
      log_->push_back({tick.frame, id_, got ? static_cast<std::int64_t>(c.run) : -1, published,
                       in_.history_misses() != exhausted_before});
    }
    out_.publish(tick, Count{tick.run});
  }

 private:
  int id_;
  rt::LatestWriter<Count, 64> out_;
  const CountTopic* in_topic_;
  rt::LatestReader<Count, 64> in_;
  std::vector<Record>* log_;
};

struct PingRun {
  std::array<std::vector<Record>, 2> logs;
  std::uint64_t deadline_misses = 0;
};

// Runs the same two-core table in virtual time (wall = false) or on the wall clock and returns
// each core's log of (frame, task, value read across cores).
PingRun run_ping(bool wall, std::uint64_t frames) {
  using P = rt::OverrunPolicy;
  // Deadlines of 4..10 ms: a wake-up a few hundred microseconds late (this VM's p99) breaks no
  // deadline, so the comparison is rarely repeated.
  const std::vector<rt::TaskSpec> specs = {{0, "ping0", 6000, 500, 20, 0, P::kCount},
                                           {1, "fast0", 4000, 500, 30, 0, P::kCount},
                                           {2, "ping1", 10000, 500, 20, 1, P::kCount},
                                           {3, "fast1", 4000, 500, 30, 1, P::kCount}};
  rt::TaskTable table(specs, 1000, 2);
  CountTopic t0("ping0"), t1("ping1"), f0("fast0"), f1("fast1");
  PingRun run;
  auto& logs = run.logs;
  for (auto& l : logs) l.reserve(frames * 3);
  PingTask ping0(0, t0, t1, logs[0]);
  PingTask fast0(1, f0, f1, logs[0]);
  PingTask ping1(2, t1, t0, logs[1]);
  PingTask fast1(3, f1, f0, logs[1]);
  const std::vector<rt::CyclicTask*> ptrs = {&ping0, &fast0, &ping1, &fast1};
  if (wall) {
    lx::WallClockExecutive exec(table, ptrs);
    exec.start(frames);
    exec.join();
    for (int c = 0; c < 2; ++c) {
      const auto m = exec.core(c).stats_message(0, 0);
      for (std::uint8_t i = 0; i < m.task_count; ++i)
        run.deadline_misses += m.tasks[i].deadline_misses;
    }
  } else {
    rt::VirtualClock world;
    rt::VirtualExecutive exec(table, world);
    exec.bind_tasks(ptrs);
    exec.run_frames(frames);
  }
  return run;
}
}  // namespace

// Logical execution time across real threads: two cores exchanging values every frame see exactly
// what the single-threaded virtual run sees, however the threads interleave. LET promises that
// only for a writer that published before the reader's frame (and a reader fewer than H values
// behind), so each record that differs is classified from what the writer had published when the
// read began: the expected value not yet published is a late writer (a host stall; timing, which
// the other test bounds); the expected value published and another one read is a logical
// mismatch, and that fails, whatever else happened in the run. Attempts with late writers are
// repeated (up to 3); the last must still have checked at least 90 % of the records.
TEST(WallClockExecutive, SameLogicalScheduleAsVirtualTime) {
  const std::uint64_t frames = 1000;
  const auto virt = run_ping(false, frames).logs;
  ASSERT_EQ(virt[0].size(), 167U + 250U);  // releases of ping0 (every 6th frame) and fast0 (4th)
  ASSERT_EQ(virt[1].size(), 100U + 250U);
  const std::size_t records = virt[0].size() + virt[1].size();
  std::size_t late = 0;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    const PingRun wall = run_ping(true, frames);
    std::size_t wrong = 0;
    late = 0;
    for (std::size_t c = 0; c < 2; ++c) {
      ASSERT_EQ(wall.logs[c].size(), virt[c].size()) << "core " << c;
      for (std::size_t i = 0; i < virt[c].size(); ++i) {
        const Record& w = wall.logs[c][i];
        const Record& v = virt[c][i];
        if (w == v) continue;
        const auto expected_generation = static_cast<std::uint64_t>(v.seen + 1);
        const bool writer_late = v.seen >= 0 && w.published < expected_generation;
        if (writer_late || w.history_exhausted) {
          ++late;
          continue;
        }
        if (wrong++ < 5) {
          ADD_FAILURE() << "core " << c << " frame " << v.frame << " task " << v.id << " read "
                        << w.seen << " with " << w.published
                        << " values published (virtual run: " << v.seen << ")";
        }
      }
    }
    std::printf(
        "attempt %d: %zu of %zu records checked equal, %zu read wrong, %zu excused (writer not "
        "yet published or history exhausted); %llu deadline misses\n",
        attempt, records - late - wrong, records, wrong, late,
        static_cast<unsigned long long>(wall.deadline_misses));
    ASSERT_EQ(wrong, 0U)
        << "records that differ from the virtual run though the writer was on time";
    if (late == 0) return;
  }
  EXPECT_LE(late, records / 10) << "too few records had an on-time writer to check LET";
}
