#include "labmm/drivers/sim/ur_emulator/nominal_kinematics.hpp"

#include <Eigen/Geometry>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"

namespace labmm::drivers::sim {
namespace {

const core::robot::ArmModel& robot_model(ArmModel model) {
  static const core::robot::ArmModel ur5e = core::robot::ur5e_model();
  static const core::robot::ArmModel ur5 = core::robot::ur5_model();
  return model == ArmModel::kUr5e ? ur5e : ur5;
}

}  // namespace

DhParameters nominal_dh(ArmModel model) {
  const auto& dh = robot_model(model).dh;
  DhParameters out;
  for (std::size_t i = 0; i < 6; ++i) {
    out.a_m[i] = dh.a_m[i];
    out.d_m[i] = dh.d_m[i];
    out.alpha_rad[i] = dh.alpha_rad[i];
    out.theta_rad[i] = dh.theta_offset_rad[i];
  }
  return out;
}

Joints flange_pose(ArmModel model, const Joints& q) {
  core::robot::Joints qj;
  for (std::size_t i = 0; i < 6; ++i) {
    qj[static_cast<Eigen::Index>(i)] = q[i];
  }
  const core::robot::Pose t = core::robot::fk_flange(robot_model(model), qj);
  const Eigen::AngleAxisd aa(t.linear());
  const Eigen::Vector3d r = aa.axis() * aa.angle();
  return {t.translation().x(), t.translation().y(), t.translation().z(), r.x(), r.y(), r.z()};
}

namespace {
Eigen::Isometry3d to_isometry(const Joints& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d r(p[3], p[4], p[5]);
  if (r.norm() > 0.0) {
    t.linear() = Eigen::AngleAxisd(r.norm(), r / r.norm()).toRotationMatrix();
  }
  t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return t;
}
}  // namespace

Joints compose_pose(const Joints& a, const Joints& b) {
  const Eigen::Isometry3d t = to_isometry(a) * to_isometry(b);
  const Eigen::AngleAxisd aa(t.linear());
  const Eigen::Vector3d r = aa.axis() * aa.angle();
  return {t.translation().x(), t.translation().y(), t.translation().z(), r.x(), r.y(), r.z()};
}

}  // namespace labmm::drivers::sim
