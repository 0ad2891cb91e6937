#pragma once
// The mobile base's controller: body velocity in, Puma frames out, feedback and faults back.
//
// Non-blocking and allocation-free: a task calls drain() at the CAN receive rate and step() at
// the control rate (step drains first). Inputs are set_command() and set_safety(); outputs are
// state() and odometry(). Time comes in as an argument (the one clock is the caller's).
//
// Mode is derived every period from latched conditions, highest first:
//   e-stop (latched until released AND re-enabled) > link down (ENETDOWN) > bus-off (an error
//   frame; ends with CAN_ERR_RESTARTED or an answer from a drive) > configuration refused
//   (read-backs wrong after every attempt: re-enable to retry) > stale feedback (a drive
//   silent while running or while being configured: ends when all answer) > configuring >
//   running.
// Leaving any of them, and a drive reporting its power-cycled flag, reconfigures all drives
// (written and read back) before set-points flow again.
//
// In running: the newest command, or zero when it is older than watchdog_periods periods,
// goes through the mecanum inverse kinematics, saturation (all four scaled together) and the
// acceleration limit, then one speed set-point per drive; a broadcast heartbeat feeds the drives'
// own watchdogs; each drive is polled for speed and position every period, the power flag and
// one auxiliary value (current, bus voltage, temperature, faults) round-robin.
#include <array>
#include <cstdint>

#include "labmm/core/robot/mecanum_kinematics.hpp"
#include "labmm/core/runtime/hal/can_port.hpp"
#include "labmm/core/runtime/messages/base_msgs.hpp"
#include "labmm/drivers/can_wheels/base_config.hpp"
#include "labmm/drivers/can_wheels/base_odometry.hpp"
#include "labmm/drivers/can_wheels/drive_configurator.hpp"
#include "labmm/drivers/can_wheels/wheel_limiter.hpp"

namespace labmm::drivers::can_wheels {

// CAN_ERR_* classes of <linux/can/error.h> (kernel ABI) carried in an error CanFrame's id.
inline constexpr std::uint32_t kCanErrorBusOff = 0x040;
inline constexpr std::uint32_t kCanErrorRestarted = 0x100;

class BaseController {
 public:
  // Frames drained per call at most: bounds the work of one call whatever the bus does.
  static constexpr int kMaxFramesPerDrain = 64;

  BaseController(core::runtime::CanPort& port, const BaseConfig& config);

  // Begins the start-up configuration.
  void start(std::int64_t now_ns);
  void set_command(const core::runtime::BaseCommandMsg& command) { command_ = command; }
  // E-stop input and explicit re-enable (a new enable_requests count is one request).
  void set_safety(const core::runtime::BaseSafetyMsg& safety);

  void drain(std::int64_t now_ns);
  void step(std::int64_t now_ns);
  // After an overrun of the wheels task (its policy is hold-safe): zero set-points to every
  // drive now, and the acceleration limiter restarts from rest. The mode is left as it is.
  void hold_safe(std::int64_t now_ns);

  const core::runtime::BaseStateMsg& state() const { return state_; }
  const core::runtime::BaseOdometryMsg& odometry() const { return odometry_.msg(); }
  const BaseConfig& config() const { return config_; }
  const core::robot::MecanumKinematics& kinematics() const { return kinematics_; }

 private:
  void handle_frame(const core::runtime::CanFrame& frame, std::int64_t now_ns);
  void handle_message(const PumaMessage& message, std::int64_t now_ns);
  int drive_index(std::uint8_t device) const;
  core::runtime::BaseMode select_mode(std::int64_t now_ns);
  void enter(core::runtime::BaseMode mode, std::int64_t now_ns);
  void run_running(std::int64_t now_ns);
  void send_setpoints(const core::robot::WheelSpeeds& wheel_radps);
  void send_polls();
  void send_stop();
  core::runtime::CanStatus send(const core::runtime::CanFrame& frame);
  bool feedback_stale(std::int64_t now_ns) const;
  void update_odometry(std::int64_t now_ns);

  core::runtime::CanPort& port_;
  BaseConfig config_;
  core::robot::MecanumKinematics kinematics_;
  DriveConfigurator configurator_;
  WheelLimiter limiter_;
  BaseOdometry odometry_;

  core::runtime::BaseCommandMsg command_{};
  core::runtime::BaseStateMsg state_{};

  // Latched conditions (see the header comment).
  bool started_ = false;
  bool estop_pressed_ = false;
  bool estop_latched_ = false;
  bool enable_requested_ = false;
  std::uint32_t enable_requests_seen_ = 0;
  bool link_down_ = false;
  bool bus_off_ = false;
  std::int64_t bus_off_since_ns_ = 0;
  bool config_failed_ = false;
  bool stale_ = false;
  bool need_config_ = false;
  bool command_timed_out_ = true;

  std::array<bool, 4> position_fresh_{};
  core::robot::WheelSpeeds position_rad_{};
  std::size_t power_rr_ = 0;
  std::size_t aux_rr_ = 0;
};

}  // namespace labmm::drivers::can_wheels
