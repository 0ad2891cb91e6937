#include "labmm/planners/motion/motion_validator.hpp"

#include <cmath>

namespace labmm::planners::motion {

bool MotionValidator::check_motion(const JointVector& a, const JointVector& b) {
  ++motion_checks_;
  const JointVector d = b - a;
  const int n = static_cast<int>(std::ceil(d.norm() / resolution_rad_));
  if (n <= 0) {
    return true;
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
