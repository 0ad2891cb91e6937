#pragma once
// The analytic stand-in for the collision model: core/robot's link capsules against a few
// axis-aligned boxes (by default the lab table top and the Ridgeback body, the same boxes as
// planners/collision's default_lab_scene: the DH base on the top plate 0.45 m above the floor, the
// 0.75 m table top at z = 0.30). The gripper's capsule stops finger_length_m short of the TCP: the
// fingers are meant to reach the object, which lies on the table. The base and shoulder capsules
// sit on the Ridgeback and are not tested against it. No self-collision: that is the real model's
// job.
#include <array>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/robot/link_geometry.hpp"
#include "labmm/planners/grasp/clearance_model.hpp"

namespace labmm::planners::grasp {

struct ClearanceBox {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
  bool is_mount = false;  // the arm stands on it: base and shoulder capsules are not tested
};

// Signed distance from segment a..b to an axis-aligned box: the exact distance when apart, minus
// the deepest penetration of the segment's sampled points when they touch.
double segment_box_signed_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const ClearanceBox& box);

class TableClearance final : public ClearanceModel {
 public:
  static constexpr int kMaxBoxes = 8;

  TableClearance(const core::robot::ArmModel& model, const core::robot::ArmFrames& frames);

  // The default scene: table top x 0.50..1.20, y -0.70..0.50, z 0.26..0.30; Ridgeback body
  // x ±0.48, y ±0.395, z -0.45..-0.01 (the mount).
  void set_default_scene();
  void clear_boxes() { box_count_ = 0; }
  // False when kMaxBoxes are already there.
  bool add_box(const ClearanceBox& box);

  double finger_length_m = 0.045;  // TCP minus this along the tool axis: end of the gripper body

  double clearance_m(const core::robot::Joints& q_rad) override;

 private:
  const core::robot::ArmModel* model_;
  core::robot::ArmFrames frames_;
  core::robot::LinkGeometry geometry_;
  std::array<ClearanceBox, kMaxBoxes> boxes_{};
  int box_count_ = 0;
};

}  // namespace labmm::planners::grasp
