// Driver against emulator over loopback TCP, wall-clock 500 Hz: the share of controller cycles
// that found no new command must stay below 0.5 % on a noisy shared VM. An attempt out of bounds
// is judged against the platform's own wake-ups (a bare 1 kHz SCHED_FIFO sleeper, probed right
// after it) in proportion (timing_excuse.hpp: the bound plus 3 x the sleeper's late ratio), and
// retried once when the platform alone missed half the bound too; beyond that it fails.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "labmm/test/platform_wakeup_probe.hpp"
#include "labmm/test/test_options.hpp"
#include "labmm/test/timing_excuse.hpp"
#include "tcp_rig.hpp"

namespace {

constexpr double kMissBound = 0.005;

struct Attempt {
  double miss = 1.0;
  std::uint64_t streaming_cycles = 0;
  bool running = false;
  std::string halt_reason;
};

// One 10 s stream of servoj setpoints; `offset` shifts every port of the rig.
Attempt stream_once(int offset, int frames) {
  // A 100 ms keepalive: this test measures missed cycles, and a shared VM stalls a process for
  // more than the default 20 ms now and then (the stall case has its own test).
  labmm::test::TcpRig rig(offset, 100);
  const bool rt = labmm::test::TcpRig::make_realtime(70);
  rig.start();
  bool armed = false;
  for (int k = 0; k < 2500 && !armed; ++k) {
    rig.driver->step(rig.wait_driver_slot());
    armed = rig.driver->state().control_connected;
  }
  EXPECT_TRUE(armed) << "driver did not arm over TCP within 5 s";
  if (!armed) return {};
  const auto q0 = rig.driver->state().q_rad;
  // Read the counters only after stopping the emulator thread; here take the baseline after a
  // settling second, by counting cycles from that point on in the driver's terms.
  std::uint64_t late = 0;
  std::int64_t prev = rig.now_ns();
  for (int k = 0; k < frames; ++k) {
    const std::int64_t t = rig.wait_rtde();
    if (t - prev > 3 * labmm::test::TcpRig::kPeriodNs / 2) {
      ++late;
    }
    prev = t;
    labmm::core::runtime::ArmSetpointMsg sp;
    sp.mode = labmm::core::runtime::ArmControlMode::kServoj;
    sp.resume_count = rig.driver->state().resume_count;
    sp.q_rad = q0;
    sp.q_rad[0] += 0.2 * std::sin(k * 0.002);
    rig.driver->set_setpoint(sp);
    rig.driver->step(t);
  }
  rig.stop();
  std::printf("RTDE packages the driver skipped (arrived two in one step): %u\n",
              rig.driver->state().skipped_packages);
  const auto& runner = rig.emulator->runner();
  const double miss =
      static_cast<double>(runner.stale_cycles()) / static_cast<double>(runner.streaming_cycles());
  std::printf("SCHED_FIFO: driver %s, emulator %s; emulator late wake-ups %llu\n",
              rt ? "yes" : "no", rig.realtime ? "yes" : "no",
              static_cast<unsigned long long>(rig.late_wakeups.load()));
  std::printf("catch-up cycles of the late emulator without a command: %llu (not counted)\n",
              static_cast<unsigned long long>(runner.catch_up_stale_cycles()));
  std::printf("streaming cycles %llu, stale %llu, miss ratio %.5f, driver late wake-ups %llu\n",
              static_cast<unsigned long long>(runner.streaming_cycles()),
              static_cast<unsigned long long>(runner.stale_cycles()), miss,
              static_cast<unsigned long long>(late));
  return {miss, runner.streaming_cycles(),
          runner.state() == labmm::drivers::sim::ExternalControlRunner::State::kRunning,
          runner.halt_reason()};
}

TEST(UrTcpTiming, ServojStreamOverLoopbackMissesUnderHalfAPercent) {
  const int frames = static_cast<int>(labmm::test::case_count(5000));  // 10 s
  Attempt a;
  double bound = kMissBound;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    a = stream_once(2100 + 20 * attempt, frames);
    bound = kMissBound;
    if (a.miss < kMissBound || !a.running) break;
    // The driver wakes half a period after the emulator's cycle: a wake-up 1 ms late misses one.
    const auto platform = labmm::test::probe_platform_wakeups(5.0, 1'000'000, 70);
    bound = labmm::test::TimingExcuse::miss_bound(kMissBound, platform);
    std::printf(
        "platform after attempt %d: a bare 1 kHz FIFO sleeper woke over 1 ms late %llu of "
        "%llu times (%.4f %%), worst %.3f ms; the bound in proportion: %.4f %%\n",
        attempt, static_cast<unsigned long long>(platform.late),
        static_cast<unsigned long long>(platform.wakeups), 100.0 * platform.late_ratio(),
        static_cast<double>(platform.worst_ns) / 1e6, 100.0 * bound);
    if (a.miss < bound) break;  // the platform's stalls account for the misses
    if (platform.late_ratio() < kMissBound / 2) break;  // the platform kept time: a's figures stand
  }
  EXPECT_TRUE(a.running) << a.halt_reason;
  EXPECT_GT(a.streaming_cycles, static_cast<std::uint64_t>(frames) * 9 / 10);
  EXPECT_LT(a.miss, bound);
}

}  // namespace
