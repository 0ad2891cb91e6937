#pragma once
// Dead reckoning from the four wheel encoder angles: each update's angle increments go through
// the mecanum forward map (least squares, so one slipping wheel is averaged, not trusted) to a
// body displacement, integrated at the mid-point heading.
#include "labmm/core/robot/mecanum_kinematics.hpp"
#include "labmm/core/runtime/messages/base_msgs.hpp"

namespace labmm::drivers::can_wheels {

class BaseOdometry {
 public:
  explicit BaseOdometry(const core::robot::MecanumKinematics& kinematics)
      : kinematics_(kinematics) {}

  // Next baseline only: after a drive reset its encoder restarts, so no increment is taken.
  void invalidate() { have_baseline_ = false; }
  void update(const core::robot::WheelSpeeds& wheel_position_rad, std::int64_t stamp_ns);
  void set_velocity(const core::robot::WheelSpeeds& wheel_speed_radps);
  const core::runtime::BaseOdometryMsg& msg() const { return msg_; }

 private:
  const core::robot::MecanumKinematics& kinematics_;
  core::robot::WheelSpeeds last_rad_{};
  bool have_baseline_ = false;
  core::runtime::BaseOdometryMsg msg_{};
};

}  // namespace labmm::drivers::can_wheels
