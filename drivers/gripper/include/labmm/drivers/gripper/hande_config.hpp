#pragma once
// Configuration of a Robotiq Hand-E and its link. Defaults are the manufacturer's (115200 8N1,
// slave 9, 50 mm stroke, 20-185 N, 20-150 mm/s).
#include <cstdint>
#include <string>

namespace labmm::drivers::gripper {

struct HandeConfig {
  // Link
  std::string device = "/dev/ttyUSB0";  // USB-RS-485 adapter, or the pty of a tool-comm bridge
  int baud = 115200;
  std::uint8_t slave_id = 9;
  std::int64_t response_timeout_ns = 50'000'000;     // per exchange, applied by the port
  std::int64_t exchange_timeout_ns = 1'000'000'000;  // driver watchdog over a stuck port
  int max_retries = 2;  // re-sends after a timeout or a corrupted answer

  // Mechanics (the register bytes are scaled linearly onto these ranges)
  double stroke_m = 0.050;  // distance between the fingers when fully open
  double speed_min_mps = 0.020;
  double speed_max_mps = 0.150;
  double force_min_n = 20.0;
  double force_max_n = 185.0;

  // Behaviour
  std::int64_t poll_period_ns = 100'000'000;  // status read rate (the gripper task runs at 10 Hz)
  std::int64_t activation_timeout_ns = 10'000'000'000;
  std::int64_t motion_timeout_margin_ns = 2'000'000'000;  // on top of stroke / speed
  double default_speed_mps = 0.100;
  double default_force_n = 60.0;
};

}  // namespace labmm::drivers::gripper
