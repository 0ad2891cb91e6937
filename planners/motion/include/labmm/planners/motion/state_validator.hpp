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

}  // namespace labmm::planners::motion
