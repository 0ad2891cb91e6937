#include "labmm/core/robot/forward_kinematics.hpp"

#include <cmath>

namespace labmm::core::robot {
namespace {

// Post-multiplies (R, p) by link i's transform Rz(θ)·Tz(d)·Tx(a)·Rx(α), written out on the
// columns of R: about 30 flops instead of a 4×4 product.
inline void apply_link(const ArmModel& m, int i, double q, Eigen::Matrix3d& R, Eigen::Vector3d& p) {
  const double th = q + m.dh.theta_offset_rad[i];
  const double ct = std::cos(th);
  const double st = std::sin(th);
  const double ca = m.cos_alpha[i];
  const double sa = m.sin_alpha[i];
  const Eigen::Vector3d x = ct * R.col(0) + st * R.col(1);
  const Eigen::Vector3d y = ct * R.col(1) - st * R.col(0);
  const Eigen::Vector3d z = R.col(2);
  p += m.dh.a_m[i] * x + m.dh.d_m[i] * z;
  R.col(0) = x;
  R.col(1) = ca * y + sa * z;
  R.col(2) = ca * z - sa * y;
}

}  // namespace

Pose fk_flange(const ArmModel& model, const Joints& q_rad) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < kDof; ++i) apply_link(model, i, q_rad[i], R, p);
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

void fk_all_links(const ArmModel& model, const Joints& q_rad, LinkFrames& frames) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  frames[0] = Pose::Identity();
  for (int i = 0; i < kDof; ++i) {
    apply_link(model, i, q_rad[i], R, p);
    frames[i + 1] = Pose::Identity();
    frames[i + 1].linear() = R;
    frames[i + 1].translation() = p;
  }
}

}  // namespace labmm::core::robot
