#include "labmm/core/robot/forward_kinematics.hpp"

#include <cmath>

#include "labmm/core/robot/detail/sin_cos.hpp"

namespace labmm::core::robot {
namespace {

// Post-multiplies (R, p) by link i's transform Rz(θ)·Tz(d)·Tx(a)·Rx(α), written out on the
// columns of R: about 30 flops instead of a 4×4 product.
inline __attribute__((always_inline)) void apply_link(const ArmModel& m, int i, double q,
                                                      Eigen::Matrix3d& R, Eigen::Vector3d& p) {
  const double th = q + m.dh.theta_offset_rad[i];
  double st = 0.0;
  double ct = 0.0;
  detail::sin_cos(th, st, ct);
  const Eigen::Vector3d x = ct * R.col(0) + st * R.col(1);
  const Eigen::Vector3d y = ct * R.col(1) - st * R.col(0);
  p += m.dh.a_m[i] * x + m.dh.d_m[i] * R.col(2);
  R.col(0) = x;
  // The UR twists are 0 and ±π/2: exact column swaps instead of products with cos α ≈ 6e-17.
  switch (m.alpha_kind[static_cast<std::size_t>(i)]) {
    case ArmModel::AlphaKind::kZero:
      R.col(1) = y;
      break;
    case ArmModel::AlphaKind::kPlusHalfPi: {
      const Eigen::Vector3d z = R.col(2);
      R.col(1) = z;
      R.col(2) = -y;
      break;
    }
    case ArmModel::AlphaKind::kMinusHalfPi: {
      const Eigen::Vector3d z = R.col(2);
      R.col(1) = -z;
      R.col(2) = y;
      break;
    }
    case ArmModel::AlphaKind::kGeneral: {
      const double ca = m.cos_alpha[static_cast<std::size_t>(i)];
      const double sa = m.sin_alpha[static_cast<std::size_t>(i)];
      const Eigen::Vector3d z = R.col(2);
      R.col(1) = ca * y + sa * z;
      R.col(2) = ca * z - sa * y;
      break;
    }
  }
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
