#pragma once
// The CAN receive drain (250 Hz, core 0): takes the drives' answers and error frames off the
// port between wheels-task releases, so feedback is stamped within 4 ms of arriving and the
// socket's receive queue never fills. Bounded: at most BaseController::kMaxFramesPerDrain
// frames per release.
#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/drivers/can_wheels/base_controller.hpp"

namespace labmm::firmware {

class CanReceiveTask final : public core::runtime::CyclicTask {
 public:
  explicit CanReceiveTask(drivers::can_wheels::BaseController& controller)
      : controller_(controller) {}

  void step(const core::runtime::Tick& tick) override { controller_.drain(tick.release_ns); }

 private:
  drivers::can_wheels::BaseController& controller_;
};

}  // namespace labmm::firmware
