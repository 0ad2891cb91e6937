#pragma once
// VirtualClock: simulated time. Nothing advances it but the program: advance_ns() and
// sleep_until_ns() jump it forward, and a jump first calls the step hook (from, to), which is
// where a simulation steps its physics with a fixed dt up to `to` — lock-step, as in ArduPilot's
// SITL and PX4's lockstep. Single-threaded by design (the virtual run is one thread).
#include <cstdint>
#include <functional>
#include <utility>

#include "labmm/core/runtime/hal/clock.hpp"

namespace labmm::core::runtime {

class VirtualClock final : public Clock {
 public:
  using StepHook = std::function<void(std::int64_t from_ns, std::int64_t to_ns)>;

  explicit VirtualClock(std::int64_t start_ns = 0) : now_ns_(start_ns) {}

  std::int64_t now_ns() const override { return now_ns_; }

  // Jumps to t_ns (never backwards), stepping the hook first.
  void sleep_until_ns(std::int64_t t_ns) override {
    if (t_ns <= now_ns_) return;
    if (hook_) hook_(now_ns_, t_ns);
    now_ns_ = t_ns;
  }

  void advance_ns(std::int64_t dt_ns) { sleep_until_ns(now_ns_ + dt_ns); }

  // Set during wiring (may allocate); called on every forward jump.
  void set_step_hook(StepHook hook) { hook_ = std::move(hook); }

 private:
  std::int64_t now_ns_;
  StepHook hook_;
};

}  // namespace labmm::core::runtime
