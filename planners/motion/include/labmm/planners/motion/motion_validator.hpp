#pragma once
// Straight joint-space motions checked at a resolution: a segment of Euclidean length L is
// checked at ceil(L / resolution) evenly spaced states (the end included, the start assumed
// valid), in bisection order (midpoint first) so that a collision is found after few checks.
// The same rule as OMPL's DiscreteMotionValidator, so both planners see identical checks.
#include <cstdint>

#include "labmm/planners/motion/state_validator.hpp"

namespace labmm::planners::motion {

inline constexpr double kDefaultResolutionRad = 0.05;

class MotionValidator {
 public:
  explicit MotionValidator(StateValidator& states, double resolution_rad = kDefaultResolutionRad)
      : states_(&states), resolution_rad_(resolution_rad) {}

  bool check_state(const JointVector& q) {
    ++state_checks_;
    return states_->is_valid(q);
  }

  // True when every checked state of a..b is valid (a itself is not checked).
  bool check_motion(const JointVector& a, const JointVector& b);

  double resolution_rad() const { return resolution_rad_; }
  std::uint64_t state_checks() const { return state_checks_; }
  std::uint64_t motion_checks() const { return motion_checks_; }
  void reset_counters() { state_checks_ = motion_checks_ = 0; }

 private:
  StateValidator* states_;
  double resolution_rad_;
  std::uint64_t state_checks_ = 0;
  std::uint64_t motion_checks_ = 0;
};

}  // namespace labmm::planners::motion
