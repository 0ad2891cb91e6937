#pragma once
// MonotonicClock: the hardware clock (CLOCK_MONOTONIC). sleep_until_ns() is clock_nanosleep with
// TIMER_ABSTIME, so a frame loop that sleeps to absolute boundaries never accumulates drift, and a
// boundary already passed returns at once. Interrupted sleeps (EINTR) are resumed.
#include <cstdint>

#include "labmm/core/runtime/hal/clock.hpp"
#include "labmm/core/runtime/workload.hpp"

namespace labmm::drivers::linux {

class MonotonicClock final : public core::runtime::Clock {
 public:
  std::int64_t now_ns() const override;
  void sleep_until_ns(std::int64_t t_ns) override;
};

// Computes (reads the clock in a loop) for a given time: the stand-in workload on hardware.
// Bounded by its argument, so legal inside a task; it is CPU load, not a wait.
class SpinWorkload final : public core::runtime::Workload {
 public:
  explicit SpinWorkload(const core::runtime::Clock& clock) : clock_(&clock) {}
  void consume_ns(std::int64_t ns) override;

 private:
  const core::runtime::Clock* clock_;
};

}  // namespace labmm::drivers::linux
