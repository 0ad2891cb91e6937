#pragma once
// The arm's collision checker as a StateValidator (joint limits first, then collisions).
#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/motion/state_validator.hpp"

namespace labmm::planners::motion {

class CheckerStateValidator final : public StateValidator {
 public:
  CheckerStateValidator(collision::ArmCollisionChecker& checker, const JointLimits& limits)
      : checker_(&checker), limits_(limits) {}

  bool is_valid(const JointVector& q_rad) override {
    return limits_.contains(q_rad) && checker_->is_valid(q_rad);
  }

 private:
  collision::ArmCollisionChecker* checker_;
  JointLimits limits_;
};

}  // namespace labmm::planners::motion
