#include "labmm/planners/grasp/grasp_family.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace labmm::planners::grasp {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

int GraspFamily::copies() const {
  if (!(yaw_period_rad > 0.0) || yaw_period_rad >= kTwoPi) return 1;
  return std::max(1, static_cast<int>(std::lround(kTwoPi / yaw_period_rad)));
}

bool GraspFamily::yaw_continuous() const {
  return yaw_half_range_rad * 2.0 >= kTwoPi / copies() - 1e-12;
}

bool GraspFamily::axial() const {
  const Eigen::Vector3d p = T_object_tcp.translation();
  const Eigen::Vector3d z = T_object_tcp.linear().col(2);
  return std::hypot(p.x(), p.y()) < 1e-9 && std::abs(std::abs(z.z()) - 1.0) < 1e-12;
}

GraspFamily record_grasp(const Pose& T_base_object, const Pose& T_base_tcp) {
  GraspFamily f;
  f.T_object_tcp = T_base_object.inverse(Eigen::Isometry) * T_base_tcp;
  return f;
}

GraspFamily define_grasp(double depth_m, double opening_m, double stand_off_m) {
  GraspFamily f;
  // Tool z = -object z, tool x = object x (the closing axis: planners/collision's Hand-E moves
  // its fingers along the flange's x, the wrist camera sits on its y); right-handed:
  // y_t = z_t × x_t = -z_o × x_o = -y_o. That is Rx(π).
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = -Eigen::Vector3d::UnitY();
  R.col(2) = -Eigen::Vector3d::UnitZ();
  f.T_object_tcp.linear() = R;
  f.T_object_tcp.translation() = Eigen::Vector3d(0.0, 0.0, -depth_m);
  f.opening_m = opening_m;
  f.stand_off_m = stand_off_m;
  return f;
}

Pose adapt_grasp(const Pose& T_base_object, const Pose& T_object_tcp) {
  return T_base_object * T_object_tcp;
}

Pose grasp_pose(const GraspFamily& family, const Pose& T_base_object, const GraspParams& p) {
  Pose T = T_base_object;
  T.rotate(Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()));
  T = T * family.T_object_tcp;
  T.rotate(Eigen::AngleAxisd(p.tilt_x_rad, Eigen::Vector3d::UnitX()));
  T.rotate(Eigen::AngleAxisd(p.tilt_y_rad, Eigen::Vector3d::UnitY()));
  T.translate(Eigen::Vector3d(0.0, 0.0, p.offset_m));
  return T;
}

Pose pre_grasp_pose(const GraspFamily& family, const Pose& T_base_tcp) {
  Pose T = T_base_tcp;
  T.translate(Eigen::Vector3d(0.0, 0.0, -family.stand_off_m));
  return T;
}

double tilt_angle_rad(const GraspParams& p) {
  return std::acos(std::clamp(std::cos(p.tilt_x_rad) * std::cos(p.tilt_y_rad), -1.0, 1.0));
}

double yaw_from_copy_rad(const GraspFamily& family, double yaw_rad) {
  const double period = kTwoPi / family.copies();
  double r = std::remainder(yaw_rad, period);  // [-period/2, period/2]
  if (r <= -period / 2.0) r += period;
  return r;
}

bool params_within(const GraspFamily& f, const GraspParams& p, double slack) {
  if (!f.yaw_continuous() &&
      std::abs(yaw_from_copy_rad(f, p.yaw_rad)) > f.yaw_half_range_rad + slack) {
    return false;
  }
  if (p.offset_m < f.offset_min_m - slack || p.offset_m > f.offset_max_m + slack) return false;
  return tilt_angle_rad(p) <= f.tilt_tolerance_rad + slack;
}

}  // namespace labmm::planners::grasp
