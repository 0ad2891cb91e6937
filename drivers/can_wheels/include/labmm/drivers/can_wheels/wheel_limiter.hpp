#pragma once
// Acceleration limit on the four wheel set-points. The change of all four is scaled by one
// factor so the wheel that would change fastest changes at the limit: like the speed
// saturation, this keeps the ratios of the change and so the direction of the acceleration.
#include "labmm/core/robot/mecanum_kinematics.hpp"

namespace labmm::drivers::can_wheels {

class WheelLimiter {
 public:
  WheelLimiter(double max_accel_radps2, double period_s)
      : max_step_radps_(max_accel_radps2 * period_s) {}

  // Moves the held set-points towards target by at most one period's change; returns them.
  const core::robot::WheelSpeeds& step(const core::robot::WheelSpeeds& target);
  // Holds zero (after a stop or a reconfiguration the drives start from rest).
  void reset() { current_.fill(0.0); }
  const core::robot::WheelSpeeds& current() const { return current_; }

 private:
  double max_step_radps_;
  core::robot::WheelSpeeds current_{};
};

}  // namespace labmm::drivers::can_wheels
