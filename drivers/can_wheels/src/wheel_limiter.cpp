#include "labmm/drivers/can_wheels/wheel_limiter.hpp"

#include <cmath>

namespace labmm::drivers::can_wheels {

const core::robot::WheelSpeeds& WheelLimiter::step(const core::robot::WheelSpeeds& target) {
  double peak = 0.0;
  for (std::size_t i = 0; i < current_.size(); ++i) {
    peak = std::fmax(peak, std::fabs(target[i] - current_[i]));
  }
  const double scale = peak > max_step_radps_ ? max_step_radps_ / peak : 1.0;
  for (std::size_t i = 0; i < current_.size(); ++i) {
    current_[i] += (target[i] - current_[i]) * scale;
  }
  return current_;
}

}  // namespace labmm::drivers::can_wheels
