#pragma once
// The wheels task (50 Hz, core 0, overrun policy hold-safe): the base controller between the
// base topics and the CAN port. Reads the newest command and safety input at release (LET),
// steps the controller with the release time, publishes the base state and odometry.
// Runs on the same core as CanReceiveTask, which shares its controller (one executive per core
// runs its tasks to completion one at a time, so the two never overlap).
#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/base_msgs.hpp"
#include "labmm/drivers/can_wheels/base_controller.hpp"

namespace labmm::firmware {

using BaseCommandTopic = core::runtime::Latest<core::runtime::BaseCommandMsg>;
using BaseSafetyTopic = core::runtime::Latest<core::runtime::BaseSafetyMsg>;
using BaseStateTopic = core::runtime::Latest<core::runtime::BaseStateMsg>;
using BaseOdometryTopic = core::runtime::Latest<core::runtime::BaseOdometryMsg>;

class BaseTask final : public core::runtime::CyclicTask {
 public:
  BaseTask(drivers::can_wheels::BaseController& controller, const BaseCommandTopic& base_command,
           const BaseSafetyTopic& base_safety, BaseStateTopic& base_state,
           BaseOdometryTopic& base_odometry);

  void init() override;
  void step(const core::runtime::Tick& tick) override;
  void hold_safe(const core::runtime::Tick& tick) override;

 private:
  drivers::can_wheels::BaseController& controller_;
  core::runtime::LatestReader<core::runtime::BaseCommandMsg> base_command_;
  core::runtime::LatestReader<core::runtime::BaseSafetyMsg> base_safety_;
  core::runtime::LatestWriter<core::runtime::BaseStateMsg> base_state_;
  core::runtime::LatestWriter<core::runtime::BaseOdometryMsg> base_odometry_;
  bool started_ = false;
};

}  // namespace labmm::firmware
