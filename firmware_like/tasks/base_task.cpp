#include "tasks/base_task.hpp"

namespace labmm::firmware {

namespace rt = core::runtime;

BaseTask::BaseTask(drivers::can_wheels::BaseController& controller,
                   const BaseCommandTopic& base_command, const BaseSafetyTopic& base_safety,
                   BaseStateTopic& base_state, BaseOdometryTopic& base_odometry)
    : controller_(controller),
      base_command_(base_command),
      base_safety_(base_safety),
      base_state_(base_state, "wheels"),
      base_odometry_(base_odometry, "wheels") {}

void BaseTask::init() {}

void BaseTask::step(const rt::Tick& tick) {
  // Start-up configuration begins at the first release, so it is on the executive's time.
  if (!started_) {
    controller_.start(tick.release_ns);
    started_ = true;
  }
  rt::BaseCommandMsg command;
  if (base_command_.read(tick, command)) controller_.set_command(command);
  rt::BaseSafetyMsg safety;
  if (base_safety_.read(tick, safety)) controller_.set_safety(safety);
  controller_.step(tick.release_ns);
  base_state_.publish(tick, controller_.state());
  base_odometry_.publish(tick, controller_.odometry());
}

void BaseTask::hold_safe(const rt::Tick& tick) {
  controller_.hold_safe(tick.release_ns);
  base_state_.publish(tick, controller_.state());
}

}  // namespace labmm::firmware
