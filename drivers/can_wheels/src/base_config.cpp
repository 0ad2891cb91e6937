#include "labmm/drivers/can_wheels/base_config.hpp"

#include <cmath>

#include "labmm/drivers/can_wheels/puma_ids.hpp"

namespace labmm::drivers::can_wheels {

namespace {
bool positive(double v) {
  return std::isfinite(v) && v > 0.0;
}
}  // namespace

const char* invalid_key(const BaseConfig& c) {
  if (c.interface[0] == '\0' || c.interface.back() != '\0') return "interface";
  for (std::size_t i = 0; i < c.device.size(); ++i) {
    // 0 is broadcast; every wheel needs its own address.
    if (c.device[i] == kBroadcastDevice || c.device[i] > kMaxDevice) return "device";
    for (std::size_t j = 0; j < i; ++j) {
      if (c.device[j] == c.device[i]) return "device";
    }
    if (c.direction[i] != 1 && c.direction[i] != -1) return "direction";
  }
  if (!positive(c.gear_ratio)) return "gear_ratio";
  if (c.encoder_cpr == 0) return "encoder_cpr";
  if (!positive(c.geometry.wheel_radius_m)) return "wheel_radius_m";
  if (!positive(c.geometry.half_track_m)) return "half_track_m";
  if (!positive(c.geometry.half_wheelbase_m)) return "half_wheelbase_m";
  if (c.control_period_ns <= 0) return "control_period_ns";
  if (c.watchdog_periods < 1) return "watchdog_periods";
  if (c.feedback_stale_ns < c.control_period_ns) return "feedback_stale_ns";
  if (c.bus_off_min_wait_ns < 0) return "bus_off_min_wait_ns";
  if (!positive(c.max_wheel_radps)) return "max_wheel_radps";
  if (!positive(c.max_wheel_accel_radps2)) return "max_wheel_accel_radps2";
  if (!std::isfinite(c.speed_kp) || !std::isfinite(c.speed_ki) || !std::isfinite(c.speed_kd)) {
    return "speed_gains";
  }
  // The motor speed at the wheel limit must fit the 16.16 set-point.
  if (c.max_wheel_radps * 60.0 * c.gear_ratio / 6.283185307179586 >= 32767.0) {
    return "max_wheel_radps";
  }
  if (c.config_frames_per_period < 1) return "config_frames_per_period";
  if (c.config_timeout_periods < 1) return "config_timeout_periods";
  if (c.config_attempts < 1) return "config_attempts";
  return nullptr;
}

}  // namespace labmm::drivers::can_wheels
