#pragma once
// Straight joint-space motions checked at a resolution: a segment of Euclidean length L is
// checked at ceil(L / resolution) evenly spaced states (the end included, the start assumed
// valid), in bisection order (midpoint first) so that a collision is found after few checks.
// The same rule as OMPL's DiscreteMotionValidator, so both planners see identical checks.
//
// The resolution must lie within [kMinResolutionRad, kMaxResolutionRad] (the constructor throws
// std::invalid_argument otherwise). A motion that would need more than kMaxMotionSteps states (a
// non-finite joint value, or a length no joint-limited motion has) is refused, never passed
// unchecked: the longest motion within UR joint limits (±2π on six joints, 4π·√6 = 30.8 rad)
// needs at most 30,782 states at the finest resolution.
#include <cstdint>
#include <optional>

#include "labmm/planners/motion/state_validator.hpp"

namespace labmm::planners::motion {

inline constexpr double kDefaultResolutionRad = 0.05;
inline constexpr double kMinResolutionRad = 1e-3;
inline constexpr double kMaxResolutionRad = 0.5;
inline constexpr std::uint64_t kMaxMotionSteps = std::uint64_t{1} << 20;

// ceil(length / resolution) as a count, or nothing when it is not finite or above
// kMaxMotionSteps (the caller then treats the motion as invalid).
std::optional<int> motion_steps(double length_rad, double resolution_rad);

class MotionValidator {
 public:
  explicit MotionValidator(StateValidator& states, double resolution_rad = kDefaultResolutionRad);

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
