#pragma once
// The fixed geometry of a lab cell, shared by both physics engines, the camera and the ground
// truth: the arm's model and mount, the tool frames (TCP between the fingertips, the camera's
// optical frame), the fingers' boxes, the book's box and its scripted path.
#include <array>

#include <Eigen/Geometry>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/drivers/sim/ur_emulator/joint_model.hpp"
#include "labmm/drivers/sim/world/scenario.hpp"

namespace labmm::drivers::sim::world {

// Hand-E fingers, in the TCP frame (closing along y, z along the tool axis, the tips at z = 0).
inline constexpr double kFingerLengthM = 0.045;     // along z, behind the tips
inline constexpr double kFingerWidthM = 0.022;      // along x
inline constexpr double kFingerThicknessM = 0.010;  // along y, outside the opening
inline constexpr double kTcpOffsetM = 0.15;         // flange → TCP along the flange's z
// Where the closing line probes the object: this far behind the tips (inside the pads).
inline constexpr double kFingerProbeM = 0.012;

struct PlanarPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

class CellGeometry {
 public:
  explicit CellGeometry(const Scenario& scenario);

  const core::robot::ArmModel& arm() const { return arm_; }
  const Eigen::Isometry3d& base_T_arm() const { return base_T_arm_; }
  const Eigen::Isometry3d& flange_T_tcp() const { return flange_T_tcp_; }
  const Eigen::Isometry3d& flange_T_camera() const { return flange_T_camera_; }

  static Eigen::Isometry3d world_T_base(const PlanarPose& base);
  Eigen::Isometry3d world_T_flange(const Eigen::Isometry3d& world_T_base, const Joints& q) const;

  // The book: half extents of its box and the box centre in the object (cover) frame.
  Eigen::Vector3d object_half_extents() const { return half_extents_; }
  Eigen::Vector3d object_box_centre() const { return {0.0, 0.0, -half_extents_.z()}; }
  // The cover's pose on the table at time t of the script (rest pose + the path's offset).
  Eigen::Isometry3d scripted_object_pose(double t_s) const;
  // The cover's height when the book lies flat on the table top (or on the floor beside it).
  double resting_cover_z(double x_m, double y_m) const;

  // The book's extent along the fingers' closing line (TCP y, at kFingerProbeM behind the tips)
  // as [s0, s1] in TCP y. False when the line misses the book.
  bool closing_chord(const Eigen::Isometry3d& tcp_T_object, double& s0, double& s1) const;

  // The four corners of the cover (object frame, counter-clockwise from -x -y).
  std::array<Eigen::Vector3d, 4> cover_corners() const;

 private:
  const Scenario* scenario_;
  core::robot::ArmModel arm_;
  Eigen::Isometry3d base_T_arm_;
  Eigen::Isometry3d flange_T_tcp_;
  Eigen::Isometry3d flange_T_camera_;
  Eigen::Vector3d half_extents_;
};

}  // namespace labmm::drivers::sim::world
