#include "labmm/drivers/ur/ur_driver.hpp"

#include <algorithm>
#include <cmath>

#include "labmm/drivers/ur/control_codec.hpp"
#include "labmm/drivers/ur/wire.hpp"

namespace labmm::drivers::ur {

using core::runtime::ArmControlMode;
using core::runtime::ArmEventKind;
using core::runtime::ArmRobotMode;
using core::runtime::ArmSafetyMode;
using core::runtime::IoStatus;
using core::runtime::OpenStatus;

namespace {
constexpr std::int64_t kPowerCommandGapNs = 1'000'000'000;
}

UrDriver::UrDriver(UrDriverConfig config, UrDriverStreams streams)
    : config_(std::move(config)),
      streams_(streams),
      rtde_(streams.rtde, config_.rtde),
      primary_(streams.primary),
      dashboard_(streams.dashboard),
      reverse_(streams.reverse),
      trajectory_(streams.trajectory, kMaxTrajectoryPoints * control::kTrajectoryPointBytes),
      script_command_(streams.script_command),
      program_(external_control_program(config_.script)),
      upload_(headless_upload(config_.script)) {}

bool UrDriver::pop_event(core::runtime::ArmEventMsg& e) {
  if (ev_count_ == 0) {
    return false;
  }
  e = events_[ev_head_];
  ev_head_ = (ev_head_ + 1) % events_.size();
  --ev_count_;
  return true;
}

void UrDriver::emit(std::int64_t now_ns, ArmEventKind kind, std::int32_t value) {
  if (ev_count_ == events_.size()) {
    ev_head_ = (ev_head_ + 1) % events_.size();  // full: the oldest event goes
    --ev_count_;
  }
  events_[(ev_head_ + ev_count_) % events_.size()] = {now_ns, kind, value};
  ++ev_count_;
}

void UrDriver::begin_connect(std::int64_t now_ns) {
  rtde_.start(now_ns);
  primary_.start(now_ns);
  dashboard_.start();
  script_sent_ns_ = -1;
  power_cmd_ns_ = -1;
  have_q_ = false;
  was_connected_ = false;
  phase_ = UrDriverPhase::kConnecting;
}

void UrDriver::lose(std::int64_t now_ns, RtdeError why) {
  last_error_ = why;
  rtde_.close();
  primary_.close();
  dashboard_.close();
  reverse_.drop();
  trajectory_.drop();
  script_command_.drop();
  if (state_.control_connected) {
    emit(now_ns, ArmEventKind::kProgramStopped);
  }
  traj_points_ = 0;
  traj_active_ = false;
  if (was_connected_) {
    emit(now_ns, ArmEventKind::kDisconnected, static_cast<std::int32_t>(why));
  } else if (why == RtdeError::kInputInUse) {
    emit(now_ns, ArmEventKind::kRtdeInputInUse);
  } else if (why == RtdeError::kFieldNotFound) {
    emit(now_ns, ArmEventKind::kRtdeFieldNotFound);
  } else if (why == RtdeError::kRefused || why == RtdeError::kUnreachable ||
             why == RtdeError::kTimeout) {
    emit(now_ns, ArmEventKind::kUnreachable, static_cast<std::int32_t>(why));
  }
  state_.rtde_connected = false;
  state_.control_connected = false;
  was_connected_ = false;
  backoff_ns_ = std::clamp(backoff_ns_ * 2, config_.backoff_min_ns, config_.backoff_max_ns);
  retry_at_ns_ = now_ns + backoff_ns_;
  phase_ = UrDriverPhase::kBackoff;
  ++reconnects_;
}

void UrDriver::update_state(std::int64_t now_ns) {
  if (!rtde_.streaming()) {
    return;
  }
  if (!have_q_) {
    const auto& r = rtde_.outputs();
    auto off = [&](std::string_view n) {
      const auto i = r.find(n);
      return i ? r.offset(*i) : SIZE_MAX;
    };
    idx_ts_ = off("timestamp");
    idx_q_ = off("actual_q");
    idx_qd_ = off("actual_qd");
    idx_tq_ = off("target_q");
    idx_pose_ = off("actual_TCP_pose");
    idx_mode_ = off("robot_mode");
    idx_safety_ = off("safety_mode");
    idx_scaling_ = off("speed_scaling");
    have_q_ = true;
  }
  if (!rtde_.take_fresh()) {
    return;
  }
  const auto v = rtde_.latest();
  state_.stamp_ns = now_ns;
  state_.rtde_connected = true;
  state_.controller_cycle = rtde_.packages();
  state_.skipped_packages = static_cast<std::uint32_t>(rtde_.skipped());
  if (idx_ts_ != SIZE_MAX) {
    state_.controller_time_s = rtde::read_double(v, idx_ts_);
  }
  if (idx_q_ != SIZE_MAX) {
    state_.q_rad = rtde::read_vector6d(v, idx_q_);
  }
  if (idx_qd_ != SIZE_MAX) {
    state_.qd_rad_s = rtde::read_vector6d(v, idx_qd_);
  }
  if (idx_tq_ != SIZE_MAX) {
    state_.target_q_rad = rtde::read_vector6d(v, idx_tq_);
  }
  if (idx_pose_ != SIZE_MAX) {
    state_.tcp_pose = rtde::read_vector6d(v, idx_pose_);
  }
  if (idx_scaling_ != SIZE_MAX) {
    state_.speed_scaling = rtde::read_double(v, idx_scaling_);
  }
  if (idx_mode_ != SIZE_MAX) {
    const auto m = static_cast<ArmRobotMode>(rtde::read_int32(v, idx_mode_));
    if (m != state_.robot_mode) {
      emit(now_ns, ArmEventKind::kRobotModeChanged, static_cast<std::int32_t>(m));
      state_.robot_mode = m;
    }
  }
  if (idx_safety_ != SIZE_MAX) {
    const auto s = static_cast<ArmSafetyMode>(rtde::read_int32(v, idx_safety_));
    if (s != state_.safety_mode) {
      emit(now_ns, ArmEventKind::kSafetyModeChanged, static_cast<std::int32_t>(s));
      if (s == ArmSafetyMode::kProtectiveStop) {
        emit(now_ns, ArmEventKind::kProtectiveStop);
      } else if (s == ArmSafetyMode::kRobotEmergencyStop ||
                 s == ArmSafetyMode::kSystemEmergencyStop) {
        emit(now_ns, ArmEventKind::kEmergencyStop, static_cast<std::int32_t>(s));
      }
      state_.safety_mode = s;
    }
  }
  state_.program_running = primary_.has_mode() && primary_.mode().program_running;
}

void UrDriver::serve_script_sender() {
  auto* s = streams_.script_sender;
  if (s == nullptr) {
    return;
  }
  if (s->open_step() != OpenStatus::kConnected) {
    sender_connected_ = false;
    return;
  }
  if (!sender_connected_) {
    sender_connected_ = true;
    request_len_ = 0;
    sender_tx_.clear();
  }
  std::array<std::byte, 64> buf{};
  while (true) {
    const auto r = s->read_some(buf);
    if (r.status == IoStatus::kWouldBlock) {
      break;
    }
    if (r.status != IoStatus::kOk) {
      s->close();
      sender_connected_ = false;
      return;
    }
    for (std::size_t i = 0; i < r.bytes; ++i) {
      const char c = static_cast<char>(buf[i]);
      if (c == '\n') {
        if (std::string_view(request_.data(), request_len_) == "request_program") {
          sender_tx_.append(as_bytes(program_));
          sender_tx_.append(as_bytes("\n"));
        }
        request_len_ = 0;
      } else if (request_len_ < request_.size()) {
        request_[request_len_++] = c;
      }
    }
  }
  if (sender_tx_.flush(*s) != IoStatus::kOk) {
    s->close();
    sender_connected_ = false;
  }
}

bool UrDriver::set_speed_fraction(double fraction) {
  const auto& in = rtde_.inputs();
  std::array<std::byte, 512> values{};
  if (in.payload_bytes() > values.size()) {
    return false;
  }
  BeWriter w(std::span<std::byte>(values).first(in.payload_bytes()));
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto n = in.name(i);
    if (n == "speed_slider_mask") {
      w.u32(1);
    } else if (n == "speed_slider_fraction") {
      w.f64(std::clamp(fraction, 0.0, 1.0));
    } else {
      for (std::size_t b = 0; b < rtde_type_size(in.field(i).type); ++b) {
        w.u8(0);
      }
    }
  }
  return w.ok() && rtde_.send_inputs(w.written());
}

bool UrDriver::start_trajectory(std::span<const control::TrajectoryPoint> points) {
  if (!state_.control_connected || trajectory_running() || points.empty() ||
      points.size() > kMaxTrajectoryPoints || !trajectory_.connected()) {
    return false;
  }
  for (const auto& p : points) {
    std::array<std::byte, control::kTrajectoryPointBytes> b{};
    control::write_trajectory_point(b, p);
    if (!trajectory_.write(b)) {
      return false;
    }
  }
  trajectory_.step();
  traj_points_ = static_cast<std::int32_t>(points.size());
  return true;
}

bool UrDriver::send_script_command(const control::ScriptCommand& command) {
  std::array<std::byte, control::kScriptCommandBytes> b{};
  control::write_script_command(b, command);
  return state_.control_connected && script_command_.write(b) && script_command_.step();
}

void UrDriver::control_step(std::int64_t now_ns) {
  const bool control = reverse_.connected();
  if (control && !state_.control_connected) {
    // (Re)armed: start from where the arm is, never from a stale target.
    cmd_q_ = state_.q_rad;
    cmd_qd_ = {};
    ++state_.resume_count;
    limited_episode_ = false;
    emit(now_ns, ArmEventKind::kResumed, static_cast<std::int32_t>(state_.resume_count));
    phase_ = UrDriverPhase::kControlling;
  } else if (!control && state_.control_connected) {
    emit(now_ns, ArmEventKind::kProgramStopped);
    traj_points_ = 0;
    traj_active_ = false;
  }
  state_.control_connected = control;
  if (!control) {
    return;
  }
  const double dt = 1.0 / (rtde_.rate_hz() > 0.0 ? rtde_.rate_hz() : 500.0);
  control::ReverseMessage m;
  m.read_timeout_ms = config_.read_timeout_ms;
  std::int32_t result = 0;
  if (traj_active_ && trajectory_.pop_result(result)) {
    traj_active_ = false;
    emit(now_ns, ArmEventKind::kTrajectoryDone, result);
    // Back to streaming from where the trajectory left the arm, never from the old target.
    cmd_q_ = state_.q_rad;
    cmd_qd_ = {};
    ++state_.resume_count;
    emit(now_ns, ArmEventKind::kResumed, static_cast<std::int32_t>(state_.resume_count));
  }
  if (traj_points_ > 0 || traj_active_) {
    m.mode = control::ControlMode::kForward;
    m.read_timeout_ms = 200;
    m.values[0] = static_cast<double>(traj_points_ > 0 ? control::TrajectoryAction::kStart
                                                       : control::TrajectoryAction::kNoop);
    m.values[1] = traj_points_;
    if (traj_points_ > 0) {
      traj_points_ = 0;
      traj_active_ = true;
    }
    std::array<std::byte, control::kReverseBytes> msg{};
    control::write_reverse(msg, m);
    if (reverse_.write(msg)) {
      ++commands_sent_;
    }
    reverse_.step();
    return;
  }
  const bool current = setpoint_.resume_count == state_.resume_count;
  const ArmControlMode mode = current ? setpoint_.mode : ArmControlMode::kServoj;
  bool limited = false;
  std::int32_t limited_joint = 0;
  const double vmax = config_.max_joint_speed_rad_s;
  const double dv = config_.max_joint_accel_rad_s2 * dt;
  if (mode == ArmControlMode::kServoj) {
    for (std::size_t i = 0; i < 6; ++i) {
      const double target = current ? setpoint_.q_rad[i] : cmd_q_[i];
      double v = (target - cmd_q_[i]) / dt;
      const double clamped =
          std::clamp(std::clamp(v, -vmax, vmax), cmd_qd_[i] - dv, cmd_qd_[i] + dv);
      if (std::abs(clamped - v) > 1e-9) {
        limited = true;
        limited_joint = static_cast<std::int32_t>(i);
      }
      v = clamped;
      cmd_qd_[i] = v;
      cmd_q_[i] += v * dt;
      if (std::abs(cmd_q_[i] - target) < 1e-12) {
        cmd_q_[i] = target;
      }
      // Never lead the measured joint by more than the servo can follow: a target that ran
      // ahead during a stall (ours or the controller's) would arrive as one over-speed step.
      const double lead = config_.max_servo_lead_rad;
      if (lead > 0.0 && have_q_) {
        const double q = state_.q_rad[i];
        const double bounded = std::clamp(cmd_q_[i], q - lead, q + lead);
        if (bounded != cmd_q_[i]) {
          cmd_q_[i] = bounded;
          limited = true;
          limited_joint = static_cast<std::int32_t>(i);
        }
      }
    }
    m.mode = control::ControlMode::kServoj;
    m.values = cmd_q_;
  } else if (mode == ArmControlMode::kSpeedj) {
    for (std::size_t i = 0; i < 6; ++i) {
      const double want = setpoint_.qd_rad_s[i];
      const double v = std::clamp(std::clamp(want, -vmax, vmax), cmd_qd_[i] - dv, cmd_qd_[i] + dv);
      if (std::abs(v - want) > 1e-9) {
        limited = true;
        limited_joint = static_cast<std::int32_t>(i);
      }
      cmd_qd_[i] = v;
    }
    cmd_q_ = state_.q_rad;
    m.mode = control::ControlMode::kSpeedj;
    m.values = cmd_qd_;
  } else {
    cmd_q_ = state_.q_rad;
    cmd_qd_ = {};
    m.mode = control::ControlMode::kIdle;
  }
  if (limited) {
    ++limited_;
    if (!limited_episode_) {
      emit(now_ns, ArmEventKind::kSetpointLimited, limited_joint);
    }
  }
  limited_episode_ = limited;
  std::array<std::byte, control::kReverseBytes> msg{};
  control::write_reverse(msg, m);
  if (reverse_.write(msg)) {
    ++commands_sent_;
  }
  reverse_.step();  // flush now: the controller reads it this cycle
}

void UrDriver::step(std::int64_t now_ns) {
  reverse_.step();
  trajectory_.step();
  script_command_.step();
  serve_script_sender();
  if (phase_ == UrDriverPhase::kBackoff) {
    if (now_ns < retry_at_ns_) {
      return;
    }
    begin_connect(now_ns);
  }
  rtde_.step(now_ns);
  primary_.step(now_ns);
  dashboard_.step(now_ns);
  if (rtde_.state() == RtdeState::kFailed) {
    return lose(now_ns, rtde_.error());
  }
  if (primary_.failed() || dashboard_.failed()) {
    return lose(now_ns, RtdeError::kClosed);
  }
  update_state(now_ns);
  if (!rtde_.streaming() || !primary_.has_version()) {
    return;
  }
  if (!was_connected_) {
    was_connected_ = true;
    backoff_ns_ = 0;
    emit(now_ns, ArmEventKind::kConnected);
  }
  const bool safe =
      state_.safety_mode == ArmSafetyMode::kNormal || state_.safety_mode == ArmSafetyMode::kReduced;
  if (safe && state_.robot_mode != ArmRobotMode::kRunning) {
    phase_ = UrDriverPhase::kPowering;
    if (config_.power_on && dashboard_.ready() &&
        (power_cmd_ns_ < 0 || now_ns - power_cmd_ns_ > kPowerCommandGapNs)) {
      if (state_.robot_mode == ArmRobotMode::kPowerOff) {
        dashboard_.send("power on");
        power_cmd_ns_ = now_ns;
      } else if (state_.robot_mode == ArmRobotMode::kIdle) {
        dashboard_.send("brake release");
        power_cmd_ns_ = now_ns;
      }
    }
  } else if (safe && !reverse_.connected()) {
    phase_ = UrDriverPhase::kArming;
    if (config_.headless &&
        (script_sent_ns_ < 0 || now_ns - script_sent_ns_ > config_.arm_retry_ns)) {
      if (primary_.send_script(upload_)) {
        script_sent_ns_ = now_ns;
      }
    }
  }
  control_step(now_ns);
}

}  // namespace labmm::drivers::ur
