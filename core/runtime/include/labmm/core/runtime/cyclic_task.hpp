#pragma once
// CyclicTask: what the executive runs. A concrete task is `XxxTask` with its topics as members
// (inputs: LatestReader / Ring consumer side; outputs: LatestWriter / Ring producer side).
//
// Contract (checked by tests with a counting allocator): init() may allocate and may fail by
// throwing; step() and hold_safe() must not allocate, lock, block or wait for I/O, and must do
// bounded work (long jobs are cut into slices, one per step). Time comes only from the Tick.
#include "labmm/core/runtime/tick.hpp"

namespace labmm::core::runtime {

class CyclicTask {
 public:
  virtual ~CyclicTask() = default;
  // Once, before the first frame, on the thread of the task's core.
  virtual void init() {}
  // Once per release, to completion.
  virtual void step(const Tick& tick) = 0;
  // After a release that overran, when the task's policy is OverrunPolicy::kHoldSafe: put the
  // outputs into their safe state (the default does nothing).
  virtual void hold_safe(const Tick& tick) { static_cast<void>(tick); }
};

}  // namespace labmm::core::runtime
