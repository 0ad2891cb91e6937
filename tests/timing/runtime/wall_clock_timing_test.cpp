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
// which says nothing about the executive. Beyond 3 runnable jobs per CPU the bounds are not
// tested; the figures are still printed.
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

bool within_bounds(const Attempt& a) {
  const double miss_ratio =
      static_cast<double>(a.control.deadline_misses) / static_cast<double>(a.control.runs);
  return miss_ratio < kMissBound && a.control.worst_start_gap_ns < kMaxStartGapNs;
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
// (a bare sleeper, nothing of the executive). An attempt out of bounds while the platform alone
// missed at least half the budget's share of wake-ups measured the host, not the executive
// (this VM's host holds vCPUs back for milliseconds at a time; cyclictest sees the same), and
// is repeated once; if the platform misses as much again, the bound cannot be tested on this
// machine and the test says so. An attempt out of bounds on a platform that kept its wake-ups
// is a failure: the executive itself is late.
TEST(WallClockExecutive, KeepsTheOneKilohertzTaskOnTime) {
  ASSERT_GE(lx::available_cpus(), 2) << "the timing test needs 2 CPUs";
  const std::uint64_t frames = labmm::test::case_count(20) * 1000;
  const double saturated = 3.0 * lx::available_cpus();
  Attempt a;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    const double load_before = load_average();
    const auto before = probe("before");
    a = run_once(frames);
    if (within_bounds(a)) break;
    const auto after = probe("after");
    const double load = std::max(load_before, load_average());
    if (load > saturated) {
      GTEST_SKIP() << "machine saturated (load average " << load << " > " << saturated
                   << "): the bounds would measure the other jobs";
    }
    const auto platform = labmm::test::merge(before, after);
    const bool platform_misses = platform.late_ratio() >= kMissBound / 2;
    if (!platform_misses) break;  // the platform kept time: the attempt's figures stand
    if (attempt == 2) {
      GTEST_SKIP() << "the platform itself woke a bare 1 kHz thread late in "
                   << 100.0 * platform.late_ratio() << " % of periods around both attempts (≥ "
                   << 50.0 * kMissBound << " %): the executive's bound cannot be tested here";
    }
    std::printf("attempt 1 out of bounds while the platform missed too; retrying once\n");
  }
  EXPECT_EQ(a.control.runs, frames);  // late frames run late; none is skipped
  EXPECT_EQ(a.perception_runs, frames / 10);
  EXPECT_LT(static_cast<double>(a.control.deadline_misses) / static_cast<double>(a.control.runs),
            kMissBound);
  EXPECT_LT(a.control.worst_start_gap_ns, kMaxStartGapNs);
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
  bool operator==(const Record&) const = default;
};

// Publishes its run number and records what it reads from the other core's topic.
class PingTask final : public rt::CyclicTask {
 public:
  PingTask(int id, CountTopic& out, const CountTopic& in, std::vector<Record>& log)
      : id_(id), out_(out, out.name()), in_(in), log_(&log) {}
  void step(const rt::Tick& tick) override {
    Count c;
    const bool got = in_.read(tick, c);
    if (log_->size() < log_->capacity()) {
      log_->push_back({tick.frame, id_, got ? static_cast<std::int64_t>(c.run) : -1});
    }
    out_.publish(tick, Count{tick.run});
  }

 private:
  int id_;
  rt::LatestWriter<Count, 64> out_;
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
// what the single-threaded virtual run sees, however the threads interleave.
TEST(WallClockExecutive, SameLogicalScheduleAsVirtualTime) {
  const std::uint64_t frames = 1000;
  const auto virt = run_ping(false, frames).logs;
  ASSERT_EQ(virt[0].size(), 167U + 250U);  // releases of ping0 (every 6th frame) and fast0 (4th)
  ASSERT_EQ(virt[1].size(), 100U + 250U);
  // LET promises equality only when writers meet their deadlines; a host stall can break that, so
  // a run that differs *and* had deadline misses is repeated (up to 3 times). A difference
  // without a miss is a bug.
  for (int attempt = 0; attempt < 3; ++attempt) {
    const PingRun wall = run_ping(true, frames);
    std::array<std::size_t, 2> differ{};
    for (std::size_t c = 0; c < 2; ++c) {
      ASSERT_EQ(wall.logs[c].size(), virt[c].size()) << "core " << c;
      for (std::size_t i = 0; i < virt[c].size(); ++i) {
        if (wall.logs[c][i] == virt[c][i]) continue;
        if (differ[c]++ == 0) {
          std::printf("core %zu first difference: frame %llu task %d saw %lld (virtual: %lld)\n", c,
                      static_cast<unsigned long long>(virt[c][i].frame), virt[c][i].id,
                      static_cast<long long>(wall.logs[c][i].seen),
                      static_cast<long long>(virt[c][i].seen));
        }
      }
    }
    if (differ[0] + differ[1] != 0 && wall.deadline_misses != 0) {
      std::printf("attempt %d: %zu records differ after %llu deadline misses; repeating\n",
                  attempt + 1, differ[0] + differ[1],
                  static_cast<unsigned long long>(wall.deadline_misses));
      continue;
    }
    EXPECT_EQ(differ[0], 0U) << "core 0 records that differ from the virtual run";
    EXPECT_EQ(differ[1], 0U) << "core 1 records that differ from the virtual run";
    return;
  }
  GTEST_SKIP() << "every wall-clock attempt had deadline misses: the host is stalling this VM";
}
