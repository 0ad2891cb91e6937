#pragma once
// The grasp tests' scene: planners/collision's default lab scene (the one the planner plans in),
// its capsule model of the arm and Hand-E, and SceneClearance on them. The *_clearance()
// functions recompute the grasp clearance with plain ArmCollisionCheckers and nothing of
// SceneClearance: the full arm against the scene without the support, the arm without its
// fingers against the support alone, and the arm against an empty scene for self-clearance.
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/collision/robot_link_frames.hpp"
#include "labmm/planners/collision/scene.hpp"
#include "labmm/planners/grasp/scene_clearance.hpp"

namespace labmm::test {

struct LabClearance {
  explicit LabClearance(planners::collision::Scene s = planners::collision::default_lab_scene(),
                        const planners::grasp::SceneClearanceConfig& cfg = {})
      : scene(std::move(s)), clearance(scene, arm, frames, cfg) {}

  // The arm's capsules, optionally without the fingers, optionally all on one link (then the
  // checker tests no self pairs: its clearance is the scene's alone).
  planners::collision::ArmCapsuleModel capsules(bool fingers, bool self_pairs) const {
    std::vector<planners::collision::LinkCapsule> c;
    for (int i = 0; i < arm.capsule_count(); ++i) {
      planners::collision::LinkCapsule k = arm.capsule(i);
      if (!fingers && k.name.substr(0, 6) == "finger") continue;
      if (!self_pairs) k.link = 0;
      c.push_back(k);
    }
    return planners::collision::ArmCapsuleModel(c);
  }

  // ArmCollisionChecker::clearance with the support exemption: min(full arm vs scene without
  // `support`, arm without fingers vs `support`); support < 0: the whole scene. With self pairs
  // or without.
  double checker_clearance(const core::robot::Joints& q, int support, bool self_pairs) const {
    namespace col = planners::collision;
    col::Scene rest = scene;
    col::Scene under;
    if (support >= 0) {
      rest.objects.erase(rest.objects.begin() + support);
      under.objects.push_back(scene.objects[static_cast<std::size_t>(support)]);
    }
    const col::ArmCapsuleModel full = capsules(true, self_pairs);
    const col::ArmCapsuleModel body = capsules(false, self_pairs);
    const col::CollisionWorld rest_world(rest);
    const col::CollisionWorld under_world(under);
    col::ArmCollisionChecker a(rest_world, full, frames);
    col::ArmCollisionChecker b(under_world, body, frames);
    return std::min(a.clearance(q), b.clearance(q));
  }

  // The arm's own clearance (non-adjacent capsules), from a checker on an empty scene.
  double self_clearance(const core::robot::Joints& q) const {
    namespace col = planners::collision;
    const col::CollisionWorld empty(col::Scene{});
    col::ArmCollisionChecker c(empty, arm, frames);
    return c.clearance(q);
  }

  // What SceneClearance reports (unbounded): the scene's clearance, and the self-clearance plus
  // the credit unless in contact.
  double independent_clearance(const core::robot::Joints& q, int support,
                               double self_credit_m = 0.005) const {
    const double self = self_clearance(q);
    return std::min(checker_clearance(q, support, false), self > 0.0 ? self + self_credit_m : 0.0);
  }

  core::robot::ArmModel model = core::robot::ur5e_model();
  planners::collision::Scene scene;
  planners::collision::ArmCapsuleModel arm = planners::collision::ArmCapsuleModel::for_arm(model);
  planners::collision::RobotLinkFrames frames{model};
  planners::grasp::SceneClearance clearance;
};

}  // namespace labmm::test
