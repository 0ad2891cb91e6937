#include "labmm/planners/collision/arm_capsule_model.hpp"

#include <cstdlib>
#include <stdexcept>

namespace labmm::planners::collision {

ArmCapsuleModel ArmCapsuleModel::ur5e(const ToolGeometry& tool) {
  // Frame i is the DH frame after joint i (standard DH, UR's table). In frame 1 the z axis is
  // joint 2's axis; the upper arm runs along x of frame 2 from the elbow (origin) back to the
  // shoulder (x = 0.425), offset 0.138 m along z by the shoulder housing; the forearm runs along
  // x of frame 3, offset 0.007 m (0.138 - 0.131 elbow offset); the wrists sit on the z axes of
  // frames 3, 4, 5. Radii: base and shoulder 0.075, upper arm 0.060, forearm 0.050, wrists 0.045.
  using V = Eigen::Vector3d;
  std::vector<LinkCapsule> c;
  c.push_back({"base", 0, 0, V(0, 0, 0.0), V(0, 0, 0.10), 0.075, false});
  c.push_back({"shoulder", 1, 1, V(0, 0, -0.05), V(0, 0, 0.14), 0.075, true});
  c.push_back({"upper_arm", 2, 2, V(0.40, 0, 0.138), V(0.03, 0, 0.138), 0.060, true});
  c.push_back({"elbow", 2, 2, V(0, 0, 0.02), V(0, 0, 0.13), 0.060, true});
  c.push_back({"forearm", 3, 3, V(0.36, 0, 0.007), V(0.03, 0, 0.007), 0.050, true});
  c.push_back({"wrist_1", 3, 4, V(0, 0, 0.05), V(0, 0, 0.16), 0.045, true});
  c.push_back({"wrist_2", 4, 5, V(0, 0, 0.04), V(0, 0, 0.13), 0.045, true});
  c.push_back({"wrist_3", 5, 6, V(0, 0, 0.03), V(0, 0, 0.08), 0.045, true});
  // Hand-E on the flange (frame 6): body about 0.11 m long, fingers to about 0.16 m.
  c.push_back({"gripper", 6, 7, V(0, 0, 0.015), V(0, 0, 0.105), 0.045, true});
  const double finger_x = 0.5 * tool.gripper_opening_m + 0.009;
  c.push_back({"finger_left", 6, 7, V(finger_x, 0, 0.115), V(finger_x, 0, 0.155), 0.009, true});
  c.push_back({"finger_right", 6, 7, V(-finger_x, 0, 0.115), V(-finger_x, 0, 0.155), 0.009, true});
  if (tool.camera) {
    // RealSense D435-class body (90 × 25 × 25 mm) on the gripper, offset along the flange's y.
    c.push_back({"camera", 6, 7, V(-0.035, 0.075, 0.05), V(0.035, 0.075, 0.05), 0.016, true});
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
