#pragma once
// One simulated Puma drive: its registers (as a power-on drive has them), an ideal speed loop
// (first-order lag of speed_time_constant_s towards the set-point, acceleration-capped), the
// encoder position quantised to its configured lines, its own link watchdog (neutral output
// when nothing reached it for watchdog_ns), and the power-cycled flag.
#include <array>
#include <cstdint>

#include "labmm/core/runtime/hal/can_port.hpp"
#include "labmm/drivers/can_wheels/puma_codec.hpp"

namespace labmm::drivers::sim::puma {

struct SimPumaDriveParams {
  std::uint8_t device = 1;
  double speed_time_constant_s = 0.03;
  double max_motor_rpm = 15000.0;
  double max_motor_accel_rpmps = 60000.0;
  double bus_voltage_v = 48.0;
  double temperature_c = 35.0;
  double idle_current_a = 0.4;
  double amps_per_krpm = 0.15;
  std::int64_t watchdog_ns = 100'000'000;
};

class SimPumaDrive {
 public:
  explicit SimPumaDrive(const SimPumaDriveParams& params = {});

  // A frame addressed to this drive (device number or broadcast). Answers go out on `port`.
  void handle(const can_wheels::PumaMessage& message, std::int64_t now_ns,
              core::runtime::CanPort& port);
  void handle_system(std::uint8_t system_index, std::int64_t now_ns);
  // Integrates speed and position over dt_s (now_ns: for the watchdog).
  void advance(double dt_s, std::int64_t now_ns);

  // Fault injection: as after a power loss (registers to defaults, motor stopped, flag set).
  void power_cycle();
  // A drive whose transceiver failed: it hears nothing and answers nothing.
  void set_silent(bool silent) { silent_ = silent; }
  bool silent() const { return silent_; }
  void set_fault_flags(std::uint8_t flags) { fault_flags_ = flags; }

  std::uint8_t device() const { return params_.device; }
  double motor_rpm() const { return motor_rpm_; }
  double motor_rev() const { return motor_rev_; }
  double setpoint_rpm() const { return setpoint_rpm_; }
  std::uint8_t control_mode() const { return mode_; }
  bool power_flag() const { return power_flag_; }
  bool enabled() const { return enabled_; }
  std::uint16_t encoder_lines() const;
  std::uint64_t frames_handled() const { return frames_handled_; }

 private:
  struct Register {
    std::uint8_t len = 0;
    std::array<std::uint8_t, 4> bytes{};
  };
  Register* reg(can_wheels::ApiClass api_class, std::uint8_t index);
  void reset_registers();
  void answer(can_wheels::ApiClass api_class, std::uint8_t index, const std::uint8_t* payload,
              std::uint8_t len, core::runtime::CanPort& port);
  void answer_status(std::uint8_t index, core::runtime::CanPort& port);

  SimPumaDriveParams params_;
  // Writable registers: the speed class's gains and reference, the configuration class.
  std::array<Register, 16> speed_regs_{};
  std::array<Register, 16> config_regs_{};
  std::uint8_t mode_ = can_wheels::kModeVoltage;
  bool enabled_ = false;
  double setpoint_rpm_ = 0.0;
  double motor_rpm_ = 0.0;
  double motor_rev_ = 0.0;
  double current_a_ = 0.0;
  bool power_flag_ = true;  // a drive that just powered up reports it
  bool silent_ = false;
  bool halted_ = false;
  std::uint8_t fault_flags_ = 0;
  std::int64_t last_heard_ns_ = 0;
  std::uint64_t frames_handled_ = 0;
};

}  // namespace labmm::drivers::sim::puma
