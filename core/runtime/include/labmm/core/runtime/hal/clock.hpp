#pragma once
// The one clock every task reads. On hardware it is CLOCK_MONOTONIC (drivers/linux); in
// simulation it is virtual time, and sleep_until() steps the world up to t (lock-step, as
// ArduPilot's SITL and PX4's lockstep do). Nothing in core/ or planners/ reads a clock: time
// comes in as an argument.
#include <cstdint>

namespace labmm::core::runtime {

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic nanoseconds since an arbitrary origin.
  virtual std::int64_t now_ns() const = 0;
  // Returns once now_ns() >= t_ns. Never returns early.
  virtual void sleep_until_ns(std::int64_t t_ns) = 0;
};

}  // namespace labmm::core::runtime
