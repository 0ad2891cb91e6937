#include "labmm/core/robot/mecanum_kinematics.hpp"

#include <Eigen/LU>
#include <cmath>

namespace labmm::core::robot {

MecanumKinematics::MecanumKinematics(const MecanumGeometry& geometry) : geometry_(geometry) {
  const double r = geometry_.wheel_radius_m;
  const double l = geometry_.lever_m();
  // The paper's rows [1 -1 -L], [1 1 L], [1 -1 L], [1 1 -L] are FL, FR, RR, RL; ours are
  // FL, FR, RL, RR.
  inverse_jacobian_ << 1.0, -1.0, -l,  // FL
      1.0, 1.0, l,                     // FR
      1.0, 1.0, -l,                    // RL
      1.0, -1.0, l;                    // RR
  inverse_jacobian_ /= r;
  // Moore-Penrose pseudo-inverse of a full-column-rank matrix: (A^T A)^-1 A^T. A^T A is
  // diagonal here (4/r^2, 4/r^2, 4 L^2/r^2), so this is exact and well conditioned.
  const Eigen::Matrix3d normal = inverse_jacobian_.transpose() * inverse_jacobian_;
  forward_jacobian_ = normal.inverse() * inverse_jacobian_.transpose();
}

WheelSpeeds MecanumKinematics::wheel_speeds(const BaseTwist& twist) const {
  const Eigen::Vector3d v(twist.vx_mps, twist.vy_mps, twist.omega_radps);
  const Eigen::Vector4d w = inverse_jacobian_ * v;
  return {w[0], w[1], w[2], w[3]};
}

BaseTwist MecanumKinematics::twist(const WheelSpeeds& wheel_radps) const {
  const Eigen::Vector4d w(wheel_radps[0], wheel_radps[1], wheel_radps[2], wheel_radps[3]);
  const Eigen::Vector3d v = forward_jacobian_ * w;
  return {v[0], v[1], v[2]};
}

double MecanumKinematics::saturate(WheelSpeeds& wheel_radps, double max_radps) {
  if (!(max_radps > 0.0) || !std::isfinite(max_radps)) {
    wheel_radps.fill(0.0);
    return 0.0;
  }
  double peak = 0.0;
  for (const double w : wheel_radps) {
    if (!std::isfinite(w)) {  // a NaN set-point must never reach a drive
      wheel_radps.fill(0.0);
      return 0.0;
    }
    peak = std::fmax(peak, std::fabs(w));
  }
  if (peak <= max_radps) return 1.0;
  const double scale = max_radps / peak;
  for (double& w : wheel_radps) w *= scale;
  return scale;
}

}  // namespace labmm::core::robot
