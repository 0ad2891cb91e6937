#include "labmm/core/robot/calibrated_model.hpp"

#include <Eigen/LU>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/jacobian.hpp"

namespace labmm::core::robot {

ArmModel calibrated_model(const ArmModel& nominal, const DhCalibration& c) {
  ArmModel m = nominal;
  for (std::size_t i = 0; i < kDof; ++i) {
    m.dh.theta_offset_rad[i] += c.delta_theta_rad[i];
    m.dh.a_m[i] += c.delta_a_m[i];
    m.dh.d_m[i] += c.delta_d_m[i];
    m.dh.alpha_rad[i] += c.delta_alpha_rad[i];
  }
  m.finalize();
  return m;
}

DhCalibration calibration_from_reported(const ArmModel& nominal,
                                        const std::array<double, kDof>& dh_theta,
                                        const std::array<double, kDof>& dh_a,
                                        const std::array<double, kDof>& dh_d,
                                        const std::array<double, kDof>& dh_alpha) {
  DhCalibration c;
  for (std::size_t i = 0; i < kDof; ++i) {
    c.delta_theta_rad[i] = dh_theta[i] - nominal.dh.theta_offset_rad[i];
    c.delta_a_m[i] = dh_a[i] - nominal.dh.a_m[i];
    c.delta_d_m[i] = dh_d[i] - nominal.dh.d_m[i];
    c.delta_alpha_rad[i] = dh_alpha[i] - nominal.dh.alpha_rad[i];
  }
  return c;
}

Eigen::Matrix<double, 6, 1> pose_error(const Pose& target, const Pose& current) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

IkSolutions solve_ik_calibrated(const ArmModel& cal, const ArmModel& nominal, const Pose& T,
                                double q6_hint_rad, int newton_steps) {
  const IkSolutions seeds = solve_ik(nominal, T, q6_hint_rad);
  IkSolutions out;
  out.status = seeds.status;
  for (int k = 0; k < seeds.count; ++k) {
    Joints q = seeds.q[static_cast<std::size_t>(k)];
    double err = 0.0;
    for (int it = 0; it <= newton_steps; ++it) {
      const auto e = pose_error(T, fk_flange(cal, q));
      err = e.cwiseAbs().maxCoeff();
      if (err < kCalibratedTolerance || it == newton_steps) break;
      // Near a singularity the undamped step would be huge: a tiny damping keeps it bounded
      // without slowing convergence elsewhere.
      const Jacobian J = jacobian_base(cal, q);
      const Eigen::Matrix<double, 6, 6> A =
          J * J.transpose() + 1e-12 * Eigen::Matrix<double, 6, 6>::Identity();
      q += J.transpose() * Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>>(A).solve(e);
    }
    if (!(err < 1e-10)) continue;
    Joints& dst = out.q[static_cast<std::size_t>(out.count++)];
    for (int i = 0; i < kDof; ++i) dst[i] = wrap_to_pi(q[i]);
  }
  if (out.count == 0) out.status = IkStatus::kUnreachable;
  return out;
}

}  // namespace labmm::core::robot
