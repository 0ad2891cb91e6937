#pragma once
// What the planners ask about a joint state. Generic: the arm's collision checker is one
// implementation, a test's analytic obstacle field another.
#include <cstdint>

#include "labmm/planners/collision/types.hpp"

namespace labmm::planners::motion {

using collision::JointVector;

class StateValidator {
 public:
  virtual ~StateValidator() = default;
  virtual bool is_valid(const JointVector& q_rad) = 0;
};

// Joint limits (rad). Planners sample inside them and never leave them.
struct JointLimits {
  JointVector lower = JointVector::Constant(-2.0 * 3.14159265358979323846);
  JointVector upper = JointVector::Constant(2.0 * 3.14159265358979323846);

  bool contains(const JointVector& q) const {
    return (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
  }
};

// The limits the planners use for a UR arm: ±2π on every joint as the controller allows, except
// the elbow at ±π. Past ±π the forearm folds through the upper arm, so the elbow's ±2π aliases
// lie in a region the arm can never reach from the usual one; a goal moved there by the ±2π
// alias rule would be unreachable.
inline JointLimits ur_planning_limits() {
  constexpr double kPi = 3.14159265358979323846;
  JointLimits limits;
  limits.lower[2] = -kPi;
  limits.upper[2] = kPi;
  return limits;
}

}  // namespace labmm::planners::motion
