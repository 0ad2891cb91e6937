#include "labmm/planners/collision/arm_capsule_model.hpp"

#include <cstdlib>

#include <Eigen/Geometry>
#include <stdexcept>

#include "labmm/core/robot/link_geometry.hpp"

namespace labmm::planners::collision {

ArmCapsuleModel ArmCapsuleModel::ur5e(const ToolGeometry& tool) {
  return for_arm(core::robot::ur5e_model(), tool);
}

ArmCapsuleModel ArmCapsuleModel::for_arm(const core::robot::ArmModel& arm,
                                         const ToolGeometry& tool) {
  // Frame i is the DH frame after joint i (standard DH). In frame 1 the z axis is joint 2's
  // axis; the upper arm runs along x of frame 2 from the elbow (origin) back to the shoulder
  // (x = -a2), offset along z by the shoulder housing; the forearm runs along x of frame 3 at
  // the forearm offset; the wrists sit on the z axes of frames 3, 4, 5. Each capsule stops a few
  // centimetres short of the next joint so that links two apart (which are tested) do not touch
  // by construction; adjacent links overlap and are never tested.
  const core::robot::LinkGeometry g = core::robot::link_geometry_for(arm);
  const double upper = -arm.dh.a_m[1];
  const double fore = -arm.dh.a_m[2];
  const double d4 = arm.dh.d_m[3];
  const double d5 = arm.dh.d_m[4];
  const double d6 = arm.dh.d_m[5];
  const double so = g.shoulder_offset_m;
  const double fo = g.forearm_offset_m;
  const double rw = g.wrist_radius_m;
  using V = Eigen::Vector3d;
  std::vector<LinkCapsule> c;
  c.push_back({"base", 0, 0, V(0, 0, 0.0), V(0, 0, arm.dh.d_m[0] - 0.06), g.base_radius_m, false});
  c.push_back({"shoulder", 1, 1, V(0, 0, -0.05), V(0, 0, so), g.base_radius_m, true});
  c.push_back(
      {"upper_arm", 2, 2, V(upper - 0.025, 0, so), V(0.03, 0, so), g.upper_arm_radius_m, true});
  c.push_back(
      {"elbow", 2, 2, V(0, 0, fo + 0.013), V(0, 0, so - 0.008), g.upper_arm_radius_m, true});
  c.push_back({"forearm", 3, 3, V(fore - 0.032, 0, fo), V(0.03, 0, fo), g.forearm_radius_m, true});
  c.push_back({"wrist_1", 3, 4, V(0, 0, fo + 0.043), V(0, 0, d4 + 0.027), rw, true});
  c.push_back({"wrist_2", 4, 5, V(0, 0, 0.04), V(0, 0, d5 + 0.03), rw, true});
  c.push_back({"wrist_3", 5, 6, V(0, 0, 0.03), V(0, 0, d6 - 0.02), rw, true});
  // Hand-E on the flange (frame 6): body about 0.11 m long, fingers to about 0.16 m.
  c.push_back({"gripper", 6, 7, V(0, 0, 0.015), V(0, 0, 0.105), g.tool_radius_m, true});
  const double finger_x = 0.5 * tool.gripper_opening_m + 0.009;
  const Eigen::Matrix3d hand = Eigen::AngleAxisd(tool.hand_yaw_rad, V::UnitZ()).toRotationMatrix();
  c.push_back({"finger_left", 6, 7, hand * V(finger_x, 0, 0.115), hand * V(finger_x, 0, 0.155),
               0.009, true});
  c.push_back({"finger_right", 6, 7, hand * V(-finger_x, 0, 0.115), hand * V(-finger_x, 0, 0.155),
               0.009, true});
  if (tool.camera) {
    // RealSense D435-class body (90 × 25 × 25 mm) on the gripper, offset along the flange's y.
    c.push_back(
        {"camera", 6, 7, hand * V(-0.035, 0.075, 0.05), hand * V(0.035, 0.075, 0.05), 0.016, true});
  }
  if (tool.holding) {
    c.push_back({"held_object", 6, 7, tool.held_a_flange_m, tool.held_b_flange_m,
                 tool.held_radius_m, true});
  }
  return ArmCapsuleModel(std::move(c));
}

ArmCapsuleModel::ArmCapsuleModel(std::vector<LinkCapsule> capsules)
    : capsules_(std::move(capsules)) {
  if (capsules_.size() > kMaxCapsules) {
    throw std::invalid_argument("ArmCapsuleModel: more than kMaxCapsules capsules");
  }
  for (std::size_t i = 0; i < capsules_.size(); ++i) {
    if (capsules_[i].frame < 0 || capsules_[i].frame > kArmDof) {
      throw std::invalid_argument("ArmCapsuleModel: capsule frame out of range");
    }
    for (std::size_t j = i + 1; j < capsules_.size(); ++j) {
      if (std::abs(capsules_[i].link - capsules_[j].link) > 1) {
        self_pairs_.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    }
  }
}

void ArmCapsuleModel::place(const LinkFrames& frames, Capsule* out) const {
  for (std::size_t i = 0; i < capsules_.size(); ++i) {
    const LinkCapsule& lc = capsules_[i];
    const Eigen::Isometry3d& T = frames[static_cast<std::size_t>(lc.frame)];
    out[i].a = T * lc.a_local;
    out[i].b = T * lc.b_local;
    out[i].radius_m = lc.radius_m;
  }
}

}  // namespace labmm::planners::collision
