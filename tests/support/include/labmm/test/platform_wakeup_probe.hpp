#pragma once
// PlatformWakeupProbe: what this machine itself gives a 1 kHz real-time thread, with no executive
// in the way. A SCHED_FIFO thread on CPU 0 (the executive's priority, pinned as its core threads
// are) sleeps to absolute 1 ms boundaries with clock_nanosleep(TIMER_ABSTIME), records how late
// each wake-up is (cyclictest's quantity) and spins the control task's 50 us; a second one on
// CPU 1 does the same with 300 us, the timing test's load on core 1. A boundary passed during a
// stall is slept into at once and counted late, as the executive runs such frames late. The
// executive cannot start a frame earlier than the kernel wakes its thread, so a wake-up later than
// the 1 kHz task's slack is a deadline the executive would miss too. The timing test runs the probe
// beside its own attempts, so a bound the platform cannot hold (a shared VM's host holding back
// vCPUs) is told apart from an executive that is late.
#include <cstdint>
#include <vector>

namespace labmm::test {

struct WakeupProbeResult {
  std::uint64_t wakeups = 0;  // CPU 0's
  std::uint64_t late = 0;     // wake-ups later than the slack
  std::int64_t worst_ns = 0;
  std::int64_t p99_ns = 0;
  double late_ratio() const {
    return wakeups == 0 ? 0.0 : static_cast<double>(late) / static_cast<double>(wakeups);
  }
};

// Probes CPU 0 for `seconds` with CPU 1 loaded; `slack_ns` is how late a wake-up may be before
// the frame it starts misses its deadline.
WakeupProbeResult probe_platform_wakeups(double seconds, std::int64_t slack_ns, int fifo_priority);

// Both probes' samples as one.
WakeupProbeResult merge(const WakeupProbeResult& a, const WakeupProbeResult& b);

}  // namespace labmm::test
