#include "labmm/planners/motion/motion_validator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace labmm::planners::motion {

std::optional<int> motion_steps(double length_rad, double resolution_rad) {
  const double steps = std::ceil(length_rad / resolution_rad);
  // Negated so that NaN (a non-finite joint value) is refused too.
  if (!(steps >= 0.0 && steps <= static_cast<double>(kMaxMotionSteps))) {
    return std::nullopt;
  }
  return static_cast<int>(steps);
}

MotionValidator::MotionValidator(StateValidator& states, double resolution_rad)
    : states_(&states), resolution_rad_(resolution_rad) {
  if (!(resolution_rad >= kMinResolutionRad && resolution_rad <= kMaxResolutionRad)) {
    throw std::invalid_argument("motion check resolution " + std::to_string(resolution_rad) +
                                " rad is outside [0.001, 0.5] rad");
  }
}

bool MotionValidator::check_motion(const JointVector& a, const JointVector& b) {
  ++motion_checks_;
  const JointVector d = b - a;
  const std::optional<int> steps = motion_steps(d.norm(), resolution_rad_);
  if (!steps) {
    return false;
  }
  const int n = *steps;
  if (n == 0) {
    return true;  // b == a, and a is assumed valid
  }
  if (!check_state(b)) {
    return false;
  }
  // Bisection order without a queue: visit the interior points i/n by dyadic levels, the
  // coarsest first (i = n/2, then n/4 and 3n/4, ...), by stepping a stride that halves.
  int stride = 1;
  while (stride < n) {
    stride <<= 1;
  }
  for (; stride > 1; stride >>= 1) {
    const int half = stride >> 1;
    for (int i = half; i < n; i += stride) {
      if (!check_state(a + d * (static_cast<double>(i) / n))) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace labmm::planners::motion
