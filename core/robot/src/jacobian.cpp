#include "labmm/core/robot/jacobian.hpp"

#include <algorithm>
#include <cmath>

#include "labmm/core/robot/forward_kinematics.hpp"

namespace labmm::core::robot {

Jacobian jacobian_base(const ArmModel& model, const Joints& q, const Eigen::Vector3d& point) {
  LinkFrames f;
  fk_all_links(model, q, f);
  const Eigen::Vector3d pe = f[6] * point;
  Jacobian J;
  for (int i = 0; i < kDof; ++i) {
    // Joint i+1 turns about z of frame i, through frame i's origin.
    const Eigen::Vector3d z = f[static_cast<std::size_t>(i)].linear().col(2);
    const Eigen::Vector3d o = f[static_cast<std::size_t>(i)].translation();
    J.block<3, 1>(0, i) = z.cross(pe - o);
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

Jacobian jacobian_tool(const ArmModel& model, const Joints& q, const Eigen::Vector3d& point) {
  const Jacobian Jb = jacobian_base(model, q, point);
  const Eigen::Matrix3d Rt = fk_flange(model, q).linear().transpose();
  Jacobian Jt;
  Jt.topRows<3>() = Rt * Jb.topRows<3>();
  Jt.bottomRows<3>() = Rt * Jb.bottomRows<3>();
  return Jt;
}

double manipulability(const Jacobian& J) {
  const double d = (J * J.transpose()).determinant();
  return d > 0.0 ? std::sqrt(d) : 0.0;
}

SingularityMargins singularity_margins(const ArmModel& m, const Joints& q) {
  const double a2 = m.dh.a_m[1];
  const double a3 = m.dh.a_m[2];
  const double d5 = m.dh.d_m[4];
  const double s3 = std::sin(q[2]);
  const double s5 = std::sin(q[4]);
  const double shoulder =
      a2 * std::cos(q[1]) + a3 * std::cos(q[1] + q[2]) + d5 * std::sin(q[1] + q[2] + q[3]);
  SingularityMargins out;
  out.elbow_sin = std::abs(s3);
  out.wrist_sin = std::abs(s5);
  out.shoulder_m = std::abs(shoulder);
  out.det_j = a2 * a3 * s3 * s5 * shoulder;
  const double reach = std::abs(a2) + std::abs(a3) + std::abs(d5);
  out.min_normalised = std::min({out.elbow_sin, out.wrist_sin, out.shoulder_m / reach});
  return out;
}

Joints joint_limit_margins(const ArmModel& m, const Joints& q) {
  return (q - m.q_min_rad).cwiseMin(m.q_max_rad - q);
}

}  // namespace labmm::core::robot
