#include "labmm/core/robot/calibrated_model.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/jacobian.hpp"

namespace labmm::core::robot {
namespace {
// The variant of q (±2π per joint) nearest to ref, without limits: the refinement works on
// unwrapped angles and wraps at the end.
Joints nearest_alias_2pi(const Joints& q, const Joints& ref) {
  Joints out;
  for (int i = 0; i < kDof; ++i) out[i] = ref[i] + wrap_to_pi(q[i] - ref[i]);
  return out;
}
}  // namespace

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

bool refine_ik_calibrated(const ArmModel& cal, const Pose& T, Joints& q, int newton_steps) {
  double err = 0.0;
  Joints x = q;
  for (int it = 0; it <= newton_steps; ++it) {
    const auto e = pose_error(T, fk_flange(cal, x));
    err = e.cwiseAbs().maxCoeff();
    if (!(err >= kCalibratedTolerance) || it == newton_steps) break;
    // Quadratic convergence from a good seed reaches 1e-6 within three steps; a branch still
    // far off then is one the calibrated arm cannot reach: stop spending steps on it.
    if (it >= 3 && err > 1e-6) break;
    // Near a singularity the undamped step would be huge: a tiny damping keeps it bounded
    // without slowing convergence elsewhere.
    const Jacobian J = jacobian_base(cal, x);
    const Eigen::Matrix<double, 6, 6> A =
        J * J.transpose() + 1e-12 * Eigen::Matrix<double, 6, 6>::Identity();
    x += J.transpose() * Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>>(A).solve(e);
  }
  if (!(err < kCalibratedAccept)) return false;
  q = x;
  return true;
}

IkSolutions solve_ik_calibrated(const ArmModel& cal, const ArmModel& nominal, const Pose& T,
                                double q6_hint_rad, int newton_steps) {
  // The calibrated arm reaches where the nominal one cannot (near a wrist singularity a few
  // millimetres turn θ6, and with it the elbow's reach, by tenths of a radian): seeds keep every
  // branch within kCalibratedSeedSlack of the nominal reach, pulled just inside.
  const IkSolutions seeds = detail::solve_ik_seeds(nominal, T, q6_hint_rad, kCalibratedSeedSlack);
  IkSolutions out;
  out.status = seeds.status;
  for (int k = 0; k < seeds.count; ++k) {
    Joints q = seeds.q[static_cast<std::size_t>(k)];
    const std::uint8_t branch = seeds.branch[static_cast<std::size_t>(k)];
    // Fixed-point steps on the same analytic branch: solve the nominal arm for the target moved by
    // the calibration's local correction C(q) = T_nominal(q)·T_calibrated(q)⁻¹. This keeps the
    // branch identity near singularities, where plain Newton from the nominal seed can fall into
    // the neighbouring branch's basin; Newton then polishes to machine precision.
    for (int it = 0; it < kCalibratedFixedPointSteps; ++it) {
      const Pose target = fk_flange(nominal, q) * fk_flange(cal, q).inverse() * T;
      const IkSolutions again = detail::solve_ik_seeds(nominal, target, q[5], kCalibratedSeedSlack);
      int match = -1;
      for (int j = 0; j < again.count; ++j) {
        if (again.branch[static_cast<std::size_t>(j)] == branch) match = j;
      }
      if (match < 0) break;
      q = nearest_alias_2pi(again.q[static_cast<std::size_t>(match)], q);
    }
    if (!refine_ik_calibrated(cal, T, q, newton_steps)) continue;
    Joints wrapped;
    for (int i = 0; i < kDof; ++i) wrapped[i] = wrap_to_pi(q[i]);
    // Two seeds near a singularity may converge to the same branch: keep it once.
    bool duplicate = false;
    for (int j = 0; j < out.count && !duplicate; ++j) {
      const Joints d = out.q[static_cast<std::size_t>(j)] - wrapped;
      double worst = 0.0;
      for (int i = 0; i < kDof; ++i) worst = std::max(worst, std::abs(wrap_to_pi(d[i])));
      duplicate = worst < 1e-9;
    }
    if (!duplicate) out.q[static_cast<std::size_t>(out.count++)] = wrapped;
  }
  if (out.count == 0) out.status = IkStatus::kUnreachable;
  return out;
}

}  // namespace labmm::core::robot
