#pragma once
// What the grasp selector needs from a collision model: the clearance of the arm at a joint
// configuration. SceneClearance (scene_clearance.hpp) answers it from planners/collision's arm
// and scene model; tests may plug in anything else.
#include "labmm/core/robot/types.hpp"

namespace labmm::planners::grasp {

class ClearanceModel {
 public:
  virtual ~ClearanceModel() = default;
  // The object about to be grasped (its frame in the DH base frame), told before the queries of a
  // selection: a model may exempt what the fingers touch by design (the object's support). Called
  // from GraspSelector::start(): it must not allocate. The default ignores it.
  virtual void set_object(const core::robot::Pose& /*T_base_object*/) {}
  // Smallest distance (m) between the arm (and gripper) at q and the scene; ≤ 0 in contact.
  // Called once per evaluation of the selector: it must not allocate. Non-const: a model may keep
  // counters or caches.
  virtual double clearance_m(const core::robot::Joints& q_rad) = 0;
};

}  // namespace labmm::planners::grasp
