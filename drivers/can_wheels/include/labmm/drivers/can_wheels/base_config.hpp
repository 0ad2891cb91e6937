#pragma once
// The base controller's configuration, defaults for the Ridgeback (a robot's own configuration
// wins). Wheel arrays are in labmm's order FL, FR, RL, RR.
#include <array>
#include <cstdint>

#include "labmm/core/robot/mecanum_kinematics.hpp"

namespace labmm::drivers::can_wheels {

struct BaseConfig {
  // The SocketCAN interface the wiring opens (the controller itself only sees a CanPort).
  std::array<char, 16> interface { 'c', 'a', 'n', '0' };
  std::array<std::uint8_t, 4> device{3, 5, 2, 4};
  // +1: a positive motor speed drives the robot forward. The right-hand drives are mounted
  // mirrored.
  std::array<std::int8_t, 4> direction{1, -1, 1, -1};
  double gear_ratio = 79.0;
  std::uint16_t encoder_cpr = 1024;
  core::robot::MecanumGeometry geometry{};

  // The wheels task's period: 50 Hz on labmm's executive (the Ridgeback's own loop is 25 Hz).
  std::int64_t control_period_ns = 20'000'000;
  // Host watchdog: zero velocity when the newest command is older than this many periods.
  int watchdog_periods = 3;
  // A drive whose newest speed/position answer is older than this is a stale-feedback fault.
  std::int64_t feedback_stale_ns = 100'000'000;
  // After a bus-off with no CAN_ERR_RESTARTED frame, a received data frame also ends the wait.
  std::int64_t bus_off_min_wait_ns = 50'000'000;

  double max_wheel_radps = 14.5;         // about 1.1 m/s at r = 0.0759 m
  double max_wheel_accel_radps2 = 20.0;  // about 1.5 m/s^2

  // Drive speed loop (written and read back at start-up).
  double speed_kp = 0.05;
  double speed_ki = 0.005;
  double speed_kd = 0.0;

  // Configuration: frames per control period (stay under the interface's txqueuelen), periods
  // to wait for the read-backs, attempts before giving up (then kFault until re-enabled).
  int config_frames_per_period = 8;
  int config_timeout_periods = 10;
  int config_attempts = 3;
};

// Checks a configuration before use. Returns nullptr when it is usable, otherwise the name of
// the first offending key (for the CLI's exit-code-2 message), e.g. "device" for a duplicate.
const char* invalid_key(const BaseConfig& config);

}  // namespace labmm::drivers::can_wheels
