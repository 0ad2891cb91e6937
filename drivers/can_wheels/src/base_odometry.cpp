#include "labmm/drivers/can_wheels/base_odometry.hpp"

#include <cmath>

namespace labmm::drivers::can_wheels {

void BaseOdometry::update(const core::robot::WheelSpeeds& wheel_position_rad,
                          std::int64_t stamp_ns) {
  if (have_baseline_) {
    core::robot::WheelSpeeds delta{};
    for (std::size_t i = 0; i < delta.size(); ++i) delta[i] = wheel_position_rad[i] - last_rad_[i];
    // The forward map is linear, so applied to angle increments it gives the displacement.
    const core::robot::BaseTwist d = kinematics_.twist(delta);
    const double mid_yaw = msg_.yaw_rad + 0.5 * d.omega_radps;
    msg_.x_m += d.vx_mps * std::cos(mid_yaw) - d.vy_mps * std::sin(mid_yaw);
    msg_.y_m += d.vx_mps * std::sin(mid_yaw) + d.vy_mps * std::cos(mid_yaw);
    msg_.yaw_rad = std::remainder(msg_.yaw_rad + d.omega_radps, 6.283185307179586476925286766559);
  }
  last_rad_ = wheel_position_rad;
  have_baseline_ = true;
  msg_.stamp_ns = stamp_ns;
}

void BaseOdometry::set_velocity(const core::robot::WheelSpeeds& wheel_speed_radps) {
  const core::robot::BaseTwist t = kinematics_.twist(wheel_speed_radps);
  msg_.vx_mps = t.vx_mps;
  msg_.vy_mps = t.vy_mps;
  msg_.omega_radps = t.omega_radps;
}

}  // namespace labmm::drivers::can_wheels
