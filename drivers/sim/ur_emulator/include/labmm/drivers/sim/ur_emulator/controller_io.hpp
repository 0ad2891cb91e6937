#pragma once
// The controller's data that its interfaces publish (RTDE outputs, primary RobotModeData) and the
// registers RTDE clients write. Owned by UrEmulator, refreshed every controller cycle.
#include <array>
#include <cstdint>

#include "labmm/drivers/sim/ur_emulator/joint_model.hpp"

namespace labmm::drivers::sim {

struct ControllerIo {
  double timestamp_s = 0.0;  // controller uptime
  std::uint64_t cycle = 0;   // controller cycles since start
  Joints q_rad{};
  Joints qd_rad_s{};
  Joints target_q_rad{};
  Joints target_qd_rad_s{};
  Joints tcp_pose{};  // actual_TCP_pose (the flange composed with tcp_offset)
  Joints tcp_offset{};
  double payload_kg = 0.0;
  std::array<double, 3> payload_cog_m{};
  std::int32_t robot_mode = 3;
  std::int32_t safety_mode = 1;
  std::int32_t runtime_state = 1;  // 1 STOPPED, 2 PLAYING, 3 PAUSING... (UR runtime_state)
  bool program_running = false;
  double speed_scaling = 1.0;
  double speed_slider_fraction = 1.0;
  std::array<std::int32_t, 48> input_int{};
  std::array<double, 48> input_double{};
  std::array<bool, 128> input_bit{};
  std::array<std::int32_t, 48> output_int{};
  std::array<double, 48> output_double{};
  std::array<bool, 128> output_bit{};
  // actual_digital_output_bits: 0-7 standard, 8-15 configurable, 16-17 tool outputs.
  std::uint64_t digital_output_bits = 0;
  std::uint64_t input_packages = 0;
};

}  // namespace labmm::drivers::sim
