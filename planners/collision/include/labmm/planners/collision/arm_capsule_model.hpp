#pragma once
// The arm (and what it carries) as capsules attached to its DH link frames: base, shoulder,
// upper arm, elbow, forearm, the three wrists, the gripper body and its two fingers at the
// current opening, the wrist camera and an optional held object. The link frames come from
// core/robot's forward kinematics (fk_all_links); this class only places the capsules.
//
// Self-collision: capsules on the same or adjacent links (link indices differing by at most 1)
// are never tested against each other; every other pair is.
#include <array>
#include <string_view>
#include <utility>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/planners/collision/types.hpp"

namespace labmm::planners::collision {

struct LinkCapsule {
  std::string_view name;
  int frame = 0;  // LinkFrames index the endpoints are expressed in
  int link = 0;   // adjacency index for the self-collision pairs
  Eigen::Vector3d a_local = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_local = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  bool check_world = true;  // false: fixed geometry that sits on its mount (the arm's base)
};

struct ToolGeometry {
  double gripper_opening_m = 0.05;  // Hand-E stroke 0..0.05 m
  bool camera = true;
  bool holding = false;  // a held object as a capsule in the flange frame
  Eigen::Vector3d held_a_flange_m = Eigen::Vector3d(0.0, 0.0, 0.14);
  Eigen::Vector3d held_b_flange_m = Eigen::Vector3d(0.0, 0.0, 0.18);
  double held_radius_m = 0.03;
  // How the hand (fingers and camera) is turned about the flange's z axis on this robot. At 0
  // the fingers move along the flange's x and the camera sits on its +y; a mount turned a quarter
  // turn (the simulated cell's: camera on +x, fingers along y) is -π/2.
  double hand_yaw_rad = 0.0;
};

class ArmCapsuleModel {
 public:
  static constexpr int kMaxCapsules = 16;

  // A UR arm's capsules: lengths from its DH table, offsets and radii from core/robot's
  // LinkGeometry (shared/specs/robot_facts.md), plus a Robotiq Hand-E, its camera and load.
  static ArmCapsuleModel for_arm(const core::robot::ArmModel& arm, const ToolGeometry& tool = {});
  // for_arm(ur5e_model()).
  static ArmCapsuleModel ur5e(const ToolGeometry& tool = {});

  explicit ArmCapsuleModel(std::vector<LinkCapsule> capsules);

  int capsule_count() const { return static_cast<int>(capsules_.size()); }
  const LinkCapsule& capsule(int i) const { return capsules_[static_cast<std::size_t>(i)]; }

  // World capsules for the given link frames; out must hold capsule_count() entries (pointer, not
  // std::span: the build is C++17 while VISPConfig.cmake overrides CMAKE_CXX_STANDARD).
  void place(const LinkFrames& frames, Capsule* out) const;

  // The non-adjacent pairs tested for self-collision.
  const std::vector<std::pair<int, int>>& self_pairs() const { return self_pairs_; }

 private:
  std::vector<LinkCapsule> capsules_;
  std::vector<std::pair<int, int>> self_pairs_;
};

}  // namespace labmm::planners::collision
