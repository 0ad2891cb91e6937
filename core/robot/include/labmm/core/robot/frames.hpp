#pragma once
// Named frames of the mobile manipulator and FK for each of them.
//
//   world ── T_world_base (the base's pose on the floor: x, y, yaw)
//   base_footprint ── T_base_mount (the arm's mount on the Ridgeback's top plate)
//   DH base (frame 0 of the DH table, z up along joint 1) ── fk_flange(q)
//   flange (DH frame 6; ROS ur_description calls it tool0) ── T_flange_tcp / T_flange_camera
// ROS's base_link is Rz(π) from the DH base (ur_description's base_link → base joint), so a pose
// from a ROS tool in base_link must be turned by Rz(π) before it is given to solve_ik.
#include <cstdint>
#include <optional>
#include <string_view>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/types.hpp"

namespace labmm::core::robot {

enum class Frame : std::uint8_t { kDhBase, kBaseLink, kFlange, kTcp, kCamera };

// "dh_base", "base_link", "flange", "tcp", "camera"; nullopt when unknown.
std::optional<Frame> frame_by_name(std::string_view name);

// The configured transforms around the arm (a deployed robot's configuration overrides these).
struct ArmFrames {
  // Robotiq Hand-E: the point between the fingertips, about 0.15 m along the flange's z axis.
  Pose T_flange_tcp = Pose(Eigen::Translation3d(0.0, 0.0, 0.15));
  // Wrist RGB-D camera optical frame (z forward along the tool's z axis), offset a few
  // centimetres from the flange axis; the default is a placeholder for the calibrated value.
  Pose T_flange_camera = Pose(Eigen::Translation3d(0.0, 0.075, 0.04));
  // The arm's DH base on the Ridgeback top plate, from base_footprint (placeholder height).
  Pose T_base_mount = Pose(Eigen::Translation3d(0.0, 0.0, 0.29));
};

// T_dhbase_baselink = Rz(π) (its own inverse).
Pose T_dhbase_baselink();

// T_dhbase_frame(q) for any named frame (kDhBase: identity, kBaseLink: Rz(π)).
Pose fk_frame(const ArmModel& model, const ArmFrames& frames, const Joints& q_rad, Frame frame);

// The flange pose that puts `frame` (kFlange, kTcp or kCamera) at T_dhbase_frame: the target to
// give solve_ik when a tool frame is commanded.
Pose flange_target_for(const ArmFrames& frames, const Pose& T_dhbase_frame, Frame frame);

// The base's planar pose on the floor (metres, rad about world z).
struct BasePose2d {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};
Pose T_world_base(const BasePose2d& base);

// Whole-body FK: T_world_frame = T_world_base ∘ T_base_mount ∘ T_dhbase_frame(q).
Pose fk_world(const ArmModel& model, const ArmFrames& frames, const BasePose2d& base,
              const Joints& q_rad, Frame frame);

}  // namespace labmm::core::robot
