#include "tasks/navigator_task.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace labmm::firmware {

namespace rt = core::runtime;

NavigatorTask::NavigatorTask(const rt::Latest<rt::BaseGoalMsg>& base_goal,
                             const rt::Latest<rt::BaseOdometryMsg>& base_odometry,
                             rt::Latest<rt::BaseCommandMsg>& base_command,
                             rt::Latest<rt::BaseNavStatusMsg>& base_nav, NavigatorLimits limits)
    : base_goal_(base_goal),
      base_odometry_(base_odometry),
      base_command_(base_command, "navigator"),
      base_nav_(base_nav, "navigator"),
      limits_(limits) {}

static double clamp_step(double target, double previous, double max_step) {
  return std::clamp(target, previous - max_step, previous + max_step);
}

void NavigatorTask::step(const rt::Tick& tick) {
  base_goal_.read(tick, goal_);
  base_odometry_.read(tick, odom_);
  const double dx = goal_.x_m - odom_.x_m;
  const double dy = goal_.y_m - odom_.y_m;
  double dyaw = std::remainder(goal_.yaw_rad - odom_.yaw_rad, 2.0 * std::numbers::pi);
  const double dist = std::hypot(dx, dy);
  // The speed toward the goal: the largest that can still stop there at accel (v² = 2·a·d),
  // capped by the top speed and, near the goal, by the proportional term that settles it. A
  // pure proportional law (v = k·d) spends most of a short drive in its exponential tail.
  const double speed = std::min({limits_.max_speed_mps, std::sqrt(2.0 * limits_.brake_mps2 * dist),
                                 limits_.gain_per_s * dist});
  const double omega = std::min({limits_.max_omega_radps,
                                 std::sqrt(2.0 * limits_.angular_accel_radps2 * std::abs(dyaw)),
                                 limits_.gain_per_s * std::abs(dyaw)});
  // The error direction in the body frame (the base command is body-frame velocity).
  const double c = std::cos(odom_.yaw_rad);
  const double s = std::sin(odom_.yaw_rad);
  const double scale = dist > 1e-9 ? speed / dist : 0.0;
  double vx = (c * dx + s * dy) * scale;
  double vy = (-s * dx + c * dy) * scale;
  double w = std::copysign(omega, dyaw);
  const bool close = dist < limits_.arrived_m && std::abs(dyaw) < limits_.arrived_rad;
  if (!goal_.active || close) vx = vy = w = 0.0;
  const double dt = static_cast<double>(tick.period_ns) * 1e-9;
  const double dv = limits_.accel_mps2 * dt;
  rt::BaseCommandMsg cmd;
  cmd.stamp_ns = tick.release_ns;
  cmd.vx_mps = clamp_step(vx, last_.vx_mps, dv);
  cmd.vy_mps = clamp_step(vy, last_.vy_mps, dv);
  cmd.omega_radps = clamp_step(w, last_.omega_radps, limits_.angular_accel_radps2 * dt);
  last_ = cmd;
  base_command_.publish(tick, cmd);

  rt::BaseNavStatusMsg st;
  st.stamp_ns = tick.release_ns;
  st.distance_m = dist;
  st.yaw_error_rad = dyaw;
  st.arrived = goal_.active && close &&
               std::hypot(odom_.vx_mps, odom_.vy_mps) < limits_.at_rest_mps &&
               std::abs(odom_.omega_radps) < limits_.at_rest_mps;
  base_nav_.publish(tick, st);
}

}  // namespace labmm::firmware
