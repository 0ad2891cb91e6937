#include "tasks/gripper_task.hpp"

namespace labmm::firmware {

namespace rt = core::runtime;

GripperTask::GripperTask(drivers::gripper::HandeDriver& driver,
                         const rt::Latest<rt::GripperCommandMsg>& gripper_command,
                         rt::Latest<rt::GripperStatusMsg>& gripper_status)
    : driver_(driver),
      gripper_command_(gripper_command),
      gripper_status_(gripper_status, "gripper") {}

void GripperTask::step(const rt::Tick& tick) {
  rt::GripperCommandMsg command;
  // A command is applied once: the topic holds the latest value; update() gives it only once.
  if (gripper_command_.update(tick, command) && !driver_.apply(command)) ++refused_;
  driver_.step(tick.release_ns);
  gripper_status_.publish(tick, driver_.status());
}

}  // namespace labmm::firmware
