#pragma once
// GripperTask: the Hand-E in the executive (10 Hz, core 0 in the reference table). Thin glue: at
// each release it takes a new command from the gripper_command topic (LET: the newest visible at
// this frame), steps the driver with the release time, and publishes its status. The driver's
// step is bounded and non-blocking; the serial exchange itself runs on ModbusRtuPort's I/O thread
// on the robot, or in-process in the simulation (SimRegisterPort).
#include <cstdint>

#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/gripper_msgs.hpp"
#include "labmm/drivers/gripper/hande_driver.hpp"

namespace labmm::firmware {

class GripperTask final : public core::runtime::CyclicTask {
 public:
  GripperTask(drivers::gripper::HandeDriver& driver,
              const core::runtime::Latest<core::runtime::GripperCommandMsg>& gripper_command,
              core::runtime::Latest<core::runtime::GripperStatusMsg>& gripper_status);

  void step(const core::runtime::Tick& tick) override;

  // Commands refused by the driver (arguments outside the configured ranges).
  std::uint64_t refused_commands() const { return refused_; }

 private:
  drivers::gripper::HandeDriver& driver_;
  core::runtime::LatestReader<core::runtime::GripperCommandMsg> gripper_command_;
  core::runtime::LatestWriter<core::runtime::GripperStatusMsg> gripper_status_;
  std::uint64_t refused_ = 0;
};

}  // namespace labmm::firmware
