#include "labmm/drivers/sim/world/cell_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "labmm/core/robot/forward_kinematics.hpp"

namespace labmm::drivers::sim::world {

CellGeometry::CellGeometry(const Scenario& scenario)
    : scenario_(&scenario), arm_(core::robot::ur5e_model()) {
  const RobotSpec& r = scenario.robot;
  base_T_arm_ = Eigen::Isometry3d(Eigen::Translation3d(r.mount_x_m, r.mount_y_m, r.mount_z_m));
  flange_T_tcp_ = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, kTcpOffsetM));
  // Optical axis z_c = (-sin t, 0, cos t) (towards the tool axis, the camera sits at +x),
  // image down y_c = (-cos t, 0, -sin t), image right x_c = y_c × z_c = flange y.
  const CameraSpec& c = scenario.camera;
  const double st = std::sin(c.tilt_rad);
  const double ct = std::cos(c.tilt_rad);
  Eigen::Matrix3d rot;
  rot.col(0) = Eigen::Vector3d(0.0, 1.0, 0.0);
  rot.col(1) = Eigen::Vector3d(-ct, 0.0, -st);
  rot.col(2) = Eigen::Vector3d(-st, 0.0, ct);
  flange_T_camera_ = Eigen::Isometry3d::Identity();
  flange_T_camera_.linear() = rot;
  flange_T_camera_.translation() = Eigen::Vector3d(c.mount_x_m, c.mount_y_m, c.mount_z_m);
  const ObjectSpec& o = scenario.object;
  half_extents_ = Eigen::Vector3d(o.width_m * 0.5, o.height_m * 0.5, o.thickness_m * 0.5);
}

Eigen::Isometry3d CellGeometry::world_T_base(const PlanarPose& base) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(base.x_m, base.y_m, 0.0);
  t.linear() = Eigen::AngleAxisd(base.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

Eigen::Isometry3d CellGeometry::world_T_flange(const Eigen::Isometry3d& world_T_base,
                                               const Joints& q) const {
  core::robot::Joints qj;
  for (int i = 0; i < 6; ++i) {
    qj[i] = q[static_cast<std::size_t>(i)];
  }
  return world_T_base * base_T_arm_ * core::robot::fk_flange(arm_, qj);
}

double CellGeometry::resting_cover_z(double x_m, double y_m) const {
  const TableSpec& t = scenario_->table;
  const bool on_table =
      std::abs(x_m - t.x_m) <= t.size_x_m * 0.5 && std::abs(y_m - t.y_m) <= t.size_y_m * 0.5;
  return (on_table ? t.height_m : 0.0) + scenario_->object.thickness_m;
}

Eigen::Isometry3d CellGeometry::scripted_object_pose(double t_s) const {
  const ObjectSpec& o = scenario_->object;
  const auto& w = scenario_->motion.waypoints;
  double dx = 0.0;
  double dy = 0.0;
  double dyaw = 0.0;
  if (!w.empty()) {
    if (t_s <= w.front().t_s) {
      dx = w.front().dx_m;
      dy = w.front().dy_m;
      dyaw = w.front().dyaw_rad;
    } else if (t_s >= w.back().t_s) {
      dx = w.back().dx_m;
      dy = w.back().dy_m;
      dyaw = w.back().dyaw_rad;
    } else {
      std::size_t i = 0;
      while (i + 1 < w.size() && w[i + 1].t_s <= t_s) {
        ++i;
      }
      const Waypoint& a = w[i];
      const Waypoint& b = w[i + 1];
      const double span = b.t_s - a.t_s;
      const double s = span > 0.0 ? (t_s - a.t_s) / span : 1.0;
      const double blend = s * s * (3.0 - 2.0 * s);  // smoothstep: zero speed at each waypoint
      dx = a.dx_m + (b.dx_m - a.dx_m) * blend;
      dy = a.dy_m + (b.dy_m - a.dy_m) * blend;
      dyaw = a.dyaw_rad + (b.dyaw_rad - a.dyaw_rad) * blend;
    }
  }
  const double x = o.x_m + dx;
  const double y = o.y_m + dy;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, resting_cover_z(o.x_m, o.y_m));
  t.linear() = Eigen::AngleAxisd(o.yaw_rad + dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

bool CellGeometry::closing_chord(const Eigen::Isometry3d& tcp_T_object, double& s0,
                                 double& s1) const {
  // The line p(s) = (0, s, -probe) in the TCP frame, in the box's frame.
  const Eigen::Isometry3d object_T_tcp = tcp_T_object.inverse();
  const Eigen::Vector3d origin =
      object_T_tcp * Eigen::Vector3d(0.0, 0.0, -kFingerProbeM) - object_box_centre();
  const Eigen::Vector3d dir = object_T_tcp.linear() * Eigen::Vector3d::UnitY();
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double h = half_extents_[k];
    if (std::abs(dir[k]) < 1e-12) {
      if (std::abs(origin[k]) > h) {
        return false;
      }
      continue;
    }
    double a = (-h - origin[k]) / dir[k];
    double b = (h - origin[k]) / dir[k];
    if (a > b) {
      std::swap(a, b);
    }
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  if (!(lo < hi)) {
    return false;
  }
  s0 = lo;
  s1 = hi;
  return true;
}

std::array<Eigen::Vector3d, 4> CellGeometry::cover_corners() const {
  const double w = half_extents_.x();
  const double h = half_extents_.y();
  return {Eigen::Vector3d(-w, -h, 0.0), Eigen::Vector3d(w, -h, 0.0), Eigen::Vector3d(w, h, 0.0),
          Eigen::Vector3d(-w, h, 0.0)};
}

}  // namespace labmm::drivers::sim::world
