#pragma once
// The UR arm driver: RTDE for state, the primary interface for the program, the dashboard for
// power, and the reverse interface for the motion stream, all stepped by step(now_ns) from the
// arm task (every 2 ms on an e-Series, 8 ms on a CB3). Nothing blocks and, after construction,
// nothing allocates on the cyclic path (the script text is built once, in the constructor).
//
// Life cycle: connect (RTDE handshake, primary VERSION, dashboard greeting) -> power on and brake
// release if asked -> upload the external-control program (headless) or wait for the URCap to
// fetch it -> the program connects back to the PC (50003, 50004, 50001) -> stream servoj/speedj.
// Losing the controller closes everything and reconnects after a bounded exponential backoff;
// every (re)arm re-initialises the setpoint from the actual joints (no snap-back).
#include <array>
#include <cstdint>
#include <string>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/core/runtime/messages/arm_msgs.hpp"
#include "labmm/drivers/ur/control_codec.hpp"
#include "labmm/drivers/ur/control_server.hpp"
#include "labmm/drivers/ur/dashboard_client.hpp"
#include "labmm/drivers/ur/external_control_script.hpp"
#include "labmm/drivers/ur/primary_client.hpp"
#include "labmm/drivers/ur/rtde_client.hpp"

namespace labmm::drivers::ur {

struct UrDriverConfig {
  ExternalControlScriptParams script;  // PC host and ports the program connects back to
  RtdeClientConfig rtde;
  bool headless = true;  // upload the program over the primary interface; else serve it on 50002
  bool power_on = true;  // power on and release the brakes over the dashboard if needed
  std::int32_t read_timeout_ms = 20;  // the program's read timeout: the keepalive
  double max_joint_speed_rad_s = 3.14159265358979;
  double max_joint_accel_rad_s2 = 40.0;
  // How far a servoj target may lead the measured joint position. The controller's servo turns
  // the lead into speed (stiffly: a few ms time constant), so a lead built up while the PC or the
  // controller stalled would come out as an over-speed and a protective stop. 0 disables.
  double max_servo_lead_rad = 0.012;
  std::int64_t backoff_min_ns = 50'000'000;
  std::int64_t backoff_max_ns =
      400'000'000;  // bounded: reconnect well within 1 s of the robot's return
  std::int64_t arm_retry_ns = 1'000'000'000;  // re-send the program if it has not connected back
};

struct UrDriverStreams {
  core::runtime::ConnectableStream& rtde;
  core::runtime::ConnectableStream& primary;
  core::runtime::ConnectableStream& dashboard;
  core::runtime::ConnectableStream& reverse;         // server, 50001
  core::runtime::ConnectableStream& trajectory;      // server, 50003
  core::runtime::ConnectableStream& script_command;  // server, 50004
  core::runtime::ConnectableStream* script_sender;   // server, 50002 (URCap), optional
};

enum class UrDriverPhase : std::uint8_t { kConnecting, kPowering, kArming, kControlling, kBackoff };

class UrDriver {
 public:
  UrDriver(UrDriverConfig config, UrDriverStreams streams);

  void step(std::int64_t now_ns);

  // The newest state (also after the connection was lost: rtde_connected says so).
  const core::runtime::ArmStateMsg& state() const { return state_; }
  // The task's setpoint. Accepted only when its resume_count equals state().resume_count, so a
  // target computed before a resume is never sent (the driver holds the actual joints instead).
  void set_setpoint(const core::runtime::ArmSetpointMsg& sp) { setpoint_ = sp; }
  bool pop_event(core::runtime::ArmEventMsg& e);

  UrDriverPhase phase() const { return phase_; }
  const RtdeClient& rtde() const { return rtde_; }
  const PrimaryClient& primary() const { return primary_; }
  RtdeError last_error() const { return last_error_; }
  std::uint64_t commands_sent() const { return commands_sent_; }
  std::uint64_t reconnects() const { return reconnects_; }
  std::uint64_t limited_setpoints() const { return limited_; }
  // Forwards a joint trajectory (MOVEJ / SPLINE points) to the program over 50003 and runs it
  // in FORWARD mode; setpoints are ignored until it ends. False if not controlling, one is
  // already running, or the points do not fit (at most kMaxTrajectoryPoints).
  static constexpr std::size_t kMaxTrajectoryPoints = 256;
  bool start_trajectory(std::span<const control::TrajectoryPoint> points);
  bool trajectory_running() const { return traj_points_ > 0 || traj_active_; }
  // Sends one script command (zero_ftsensor, set_payload, tool voltage, force mode, ...) on
  // 50004. False if the program is not connected or the queue is full.
  bool send_script_command(const control::ScriptCommand& command);
  // Writes the speed slider (RTDE inputs speed_slider_mask, speed_slider_fraction).
  bool set_speed_fraction(double fraction);

 private:
  void begin_connect(std::int64_t now_ns);
  void lose(std::int64_t now_ns, RtdeError why);
  void update_state(std::int64_t now_ns);
  void control_step(std::int64_t now_ns);
  void serve_script_sender();
  void emit(std::int64_t now_ns, core::runtime::ArmEventKind kind, std::int32_t value = 0);

  UrDriverConfig config_;
  UrDriverStreams streams_;
  RtdeClient rtde_;
  PrimaryClient primary_;
  DashboardClient dashboard_;
  ControlServer reverse_;
  ControlServer trajectory_;
  ControlServer script_command_;
  std::string program_;  // built once
  std::string upload_;

  UrDriverPhase phase_ = UrDriverPhase::kBackoff;
  std::int64_t backoff_ns_ = 0;
  std::int64_t retry_at_ns_ = 0;
  std::int64_t script_sent_ns_ = -1;
  std::int64_t power_cmd_ns_ = -1;
  RtdeError last_error_ = RtdeError::kNone;
  bool was_connected_ = false;

  core::runtime::ArmStateMsg state_;
  core::runtime::ArmSetpointMsg setpoint_;
  std::array<double, 6> cmd_q_{};
  std::array<double, 6> cmd_qd_{};
  bool limited_episode_ = false;
  std::size_t idx_q_ = 0, idx_qd_ = 0, idx_tq_ = 0, idx_pose_ = 0, idx_mode_ = 0, idx_safety_ = 0,
              idx_scaling_ = 0, idx_ts_ = 0;
  bool have_q_ = false;
  std::int32_t traj_points_ = 0;  // points announced in the next START
  bool traj_active_ = false;

  std::array<core::runtime::ArmEventMsg, 64> events_{};
  std::size_t ev_head_ = 0;
  std::size_t ev_count_ = 0;

  std::uint64_t commands_sent_ = 0;
  std::uint64_t reconnects_ = 0;
  std::uint64_t limited_ = 0;

  // URCap script sender
  std::array<char, 64> request_{};
  std::size_t request_len_ = 0;
  bool sender_connected_ = false;
  TxBuffer sender_tx_{1 << 16};
};

}  // namespace labmm::drivers::ur
