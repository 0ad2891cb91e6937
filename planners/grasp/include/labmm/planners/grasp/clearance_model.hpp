#pragma once
// What the grasp selector needs from a collision model: the signed clearance of the arm at a joint
// configuration. planners/collision's checker plugs in through a two-line adapter; TableClearance
// is the analytic stand-in for tests and the benchmark.
#include "labmm/core/robot/types.hpp"

namespace labmm::planners::grasp {

class ClearanceModel {
 public:
  virtual ~ClearanceModel() = default;
  // Smallest distance (m) between the arm (and gripper) at q and the scene; ≤ 0 in contact
  // (negative: penetration, when the model knows it). Called once per evaluation of the selector:
  // it must not allocate. Non-const: a checker may keep counters or caches.
  virtual double clearance_m(const core::robot::Joints& q_rad) = 0;
};

}  // namespace labmm::planners::grasp
