#include "labmm/drivers/sim/ur_emulator/external_control_runner.hpp"

#include <algorithm>
#include <cmath>

namespace labmm::drivers::sim {

namespace control = ur::control;
using control::ControlMode;
using core::runtime::IoStatus;
using core::runtime::OpenStatus;

namespace {
constexpr int kConnectAttempts = 5;
constexpr std::int64_t kAttemptGapNs = 200'000'000;
constexpr double kMaxSetpointSpeedRadS = 20.0;  // the script ignores faster setpoints (popup)

bool realtime(ControlMode m) {
  return m == ControlMode::kServoj || m == ControlMode::kSpeedj || m == ControlMode::kSpeedl ||
         m == ControlMode::kPose || m == ControlMode::kTorque;
}

// Reads into buf until it holds `need` bytes. False when the stream ended.
bool fill(core::runtime::ConnectableStream& s, std::byte* buf, std::size_t& len, std::size_t need) {
  while (len < need) {
    const auto r = s.read_some(std::span<std::byte>(buf + len, need - len));
    if (r.status == IoStatus::kOk) {
      len += r.bytes;
      continue;
    }
    return r.status == IoStatus::kWouldBlock;
  }
  return true;
}
}  // namespace

void ExternalControlRunner::start(const ExternalControlParams& p, std::int64_t now_ns) {
  close_all();
  params_ = p;
  socks_ = {factory_.client(p.host, p.trajectory_port),
            factory_.client(p.host, p.script_command_port),
            factory_.client(p.host, p.reverse_port)};
  state_ = State::kConnecting;
  connecting_ = 0;
  attempts_ = 0;
  next_attempt_ns_ = now_ns;
  got_first_ = false;
  deadline_ns_ = 0;
  rlen_ = tlen_ = clen_ = 0;
  mode_ = ControlMode::kIdle;
  traj_ = {};
  script_ = {};
  halt_reason_.clear();
  servo_q_ = model_.q();
  servo_qd_ = {};
}

void ExternalControlRunner::close_all() {
  for (auto* s : socks_) {
    if (s != nullptr) {
      s->close();
    }
  }
  socks_ = {};
}

void ExternalControlRunner::halt(std::string reason) {
  halt_reason_ = std::move(reason);
  close_all();
  state_ = State::kHalted;
}

void ExternalControlRunner::stop(std::string reason) {
  if (running()) {
    model_.stopj(4.0);
    halt(std::move(reason));
  }
}

void ExternalControlRunner::connect_step(std::int64_t now_ns) {
  if (now_ns < next_attempt_ns_) {
    return;
  }
  auto* s = socks_[connecting_];
  const auto st = s != nullptr ? s->open_step() : OpenStatus::kRefused;
  if (st == OpenStatus::kConnected) {
    ++connecting_;
    attempts_ = 0;
    if (connecting_ == socks_.size()) {
      state_ = State::kRunning;
    }
    return;
  }
  if (st == OpenStatus::kInProgress) {
    return;
  }
  if (++attempts_ >= kConnectAttempts) {
    halt("popup: could not connect to the PC (port " +
         std::to_string(connecting_ == 0   ? params_.trajectory_port
                        : connecting_ == 1 ? params_.script_command_port
                                           : params_.reverse_port) +
         ")");
    return;
  }
  if (s != nullptr) {
    s->close();
  }
  next_attempt_ns_ = now_ns + kAttemptGapNs;
}

void ExternalControlRunner::apply(const control::ReverseMessage& m) {
  if (mode_ == ControlMode::kToolInContact && m.mode != ControlMode::kStopped) {
    return;  // in contact the arm holds until tool-contact detection is ended
  }
  const ControlMode prev = mode_;
  mode_ = m.mode;
  switch (m.mode) {
    case ControlMode::kServoj: {
      const Joints& ref = prev == ControlMode::kServoj ? servo_q_ : model_.q();
      bool too_fast = false;
      for (std::size_t i = 0; i < 6; ++i) {
        too_fast =
            too_fast || std::abs(m.values[i] - ref[i]) / params_.steptime_s > kMaxSetpointSpeedRadS;
      }
      if (too_fast) {
        ++ignored_;  // the real script shows a popup and keeps the previous target
        return;
      }
      for (std::size_t i = 0; i < 6; ++i) {
        servo_qd_[i] =
            prev == ControlMode::kServoj ? (m.values[i] - servo_q_[i]) / params_.steptime_s : 0.0;
      }
      servo_q_ = m.values;
      fresh_ = true;
      break;
    }
    case ControlMode::kSpeedj:
      model_.speedj(m.values, 40.0);
      break;
    case ControlMode::kForward: {
      const auto action = static_cast<int>(m.values[0]);
      const auto count = static_cast<std::int32_t>(m.values[1]);
      if (action == static_cast<int>(control::TrajectoryAction::kStart)) {
        if (!traj_.active()) {
          traj_.start(count, model_.q());
        }
      } else if (action == static_cast<int>(control::TrajectoryAction::kStreamStart)) {
        if (!traj_.active()) {
          traj_.stream_start(model_.q());
        }
      } else if (action == static_cast<int>(control::TrajectoryAction::kStreamEnd)) {
        traj_.stream_end(count);
      } else if (action == static_cast<int>(control::TrajectoryAction::kCancel)) {
        if (const auto r = traj_.cancel()) {
          model_.stopj(4.0);
          send_result(*r);
        }
      }
      break;
    }
    case ControlMode::kIdle:
    case ControlMode::kUninitialized:
      if (prev != ControlMode::kIdle) {
        model_.stopj(4.0);
      }
      break;
    case ControlMode::kStopped:
      model_.stopj(4.0);
      halt("MODE_STOPPED");
      return;
    default:
      break;  // SPEEDL, POSE, FREEDRIVE, TORQUE: not emulated; the arm holds
  }
}

bool ExternalControlRunner::read_reverse(std::int64_t now_ns) {
  auto& s = *socks_[2];
  bool any = false;
  while (true) {
    if (!fill(s, rbuf_.data(), rlen_, control::kReverseBytes)) {
      halt("reverse_socket closed");
      return any;
    }
    if (rlen_ < control::kReverseBytes) {
      return any;
    }
    rlen_ = 0;
    const auto m =
        control::parse_reverse(std::span<const std::byte>(rbuf_).first(control::kReverseBytes));
    if (!m) {
      continue;
    }
    any = true;
    ++commands_;
    got_first_ = true;
    std::int64_t timeout_ms = m->read_timeout_ms;
    if (realtime(m->mode)) {
      timeout_ms = std::clamp<std::int64_t>(
          timeout_ms, static_cast<std::int64_t>(params_.steptime_s * 1000.0 + 0.5), 200);
    }
    deadline_ns_ = timeout_ms > 0 ? now_ns + timeout_ms * 1'000'000 : 0;
    apply(*m);
    if (state_ != State::kRunning) {
      return any;
    }
  }
}

void ExternalControlRunner::read_trajectory() {
  auto& s = *socks_[0];
  while (true) {
    if (!fill(s, tbuf_.data(), tlen_, control::kTrajectoryPointBytes)) {
      return;
    }
    if (tlen_ < control::kTrajectoryPointBytes) {
      return;
    }
    tlen_ = 0;
    if (auto p = control::parse_trajectory_point(tbuf_)) {
      traj_.push(*p);
    }
  }
}

void ExternalControlRunner::read_script_commands() {
  auto& s = *socks_[1];
  while (true) {
    if (!fill(s, cbuf_.data(), clen_, control::kScriptCommandBytes)) {
      return;
    }
    if (clen_ < control::kScriptCommandBytes) {
      return;
    }
    clen_ = 0;
    if (const auto c = control::parse_script_command(cbuf_)) {
      ++script_commands_;
      apply(*c);
    }
  }
}

void ExternalControlRunner::apply(const control::ScriptCommand& c) {
  // Command numbers and arguments as the external-control program reads them.
  const auto& a = c.args;
  std::array<std::byte, 4> out{};
  switch (c.command) {
    case 1:   // set_payload(mass, cog)
    case 12:  // set_target_payload(mass, cog, inertia, transition time)
      script_.payload_kg = a[0];
      script_.payload_cog_m = {a[1], a[2], a[3]};
      break;
    case 10:  // set_tcp(p[...])
      script_.tcp_offset = {a[0], a[1], a[2], a[3], a[4], a[5]};
      break;
    case 5:  // start tool contact detection
      script_.tool_contact_armed = true;
      break;
    case 6:  // end tool contact detection: CANCELED unless contact was found
      if (script_.tool_contact_armed && mode_ != ControlMode::kToolInContact) {
        control::write_result(out, 1);
        socks_[1]->write_some(out);
      }
      script_.tool_contact_armed = false;
      if (mode_ == ControlMode::kToolInContact) {
        mode_ = ControlMode::kIdle;
      }
      break;
    case 0:  // zero_ftsensor: the emulated sensor reads 0 anyway
      break;
    case 3:
      script_.force_mode = true;
      notes_.emplace_back("force_mode accepted without effect (no contact forces emulated)");
      break;
    case 4:
      script_.force_mode = false;
      break;
    default:
      notes_.emplace_back("script command " + std::to_string(c.command) +
                          " accepted without effect");
      break;
  }
}

void ExternalControlRunner::tool_contact_step() {
  if (!script_.tool_contact_armed || mode_ == ControlMode::kToolInContact ||
      !model_.tool_in_contact()) {
    return;
  }
  // As the program: stop, leave the current motion, report SUCCESS on the script-command socket.
  if (mode_ == ControlMode::kForward) {
    (void)traj_.cancel();
  }
  mode_ = ControlMode::kToolInContact;
  model_.stopj(4.0);
  std::array<std::byte, 4> out{};
  control::write_result(out, 0);
  socks_[1]->write_some(out);
}

void ExternalControlRunner::send_result(control::TrajectoryResult r) {
  std::array<std::byte, 4> out{};
  control::write_result(out, static_cast<std::int32_t>(r));
  socks_[0]->write_some(out);
  if (r == control::TrajectoryResult::kSuccess) {
    ++trajectories_done_;
  }
}

void ExternalControlRunner::run_trajectory(double dt) {
  if (!traj_.active()) {
    return;
  }
  Joints q{};
  const auto result = traj_.step(dt, q);
  if (result == control::TrajectoryResult::kFailure) {
    model_.stopj(4.0);  // as the program does before it reports the failure
  } else {
    model_.servoj(q, params_.lookahead_s, params_.gain);
  }
  if (result) {
    send_result(*result);
  }
}

void ExternalControlRunner::step(std::int64_t now_ns, double dt, bool on_time) {
  if (state_ == State::kConnecting) {
    connect_step(now_ns);
    return;
  }
  if (state_ != State::kRunning) {
    return;
  }
  read_trajectory();
  read_script_commands();
  tool_contact_step();
  const bool fresh_msg = read_reverse(now_ns);
  if (state_ != State::kRunning) {
    return;
  }
  if (!fresh_msg && got_first_ && deadline_ns_ != 0 && now_ns > deadline_ns_) {
    ++timeouts_;
    model_.stopj(4.0);
    halt("Socket timed out waiting for command on reverse_socket");
    return;
  }
  if (mode_ == ControlMode::kServoj || mode_ == ControlMode::kSpeedj) {
    ++streaming_cycles_;
    if (!fresh_msg) {
      ++(on_time ? stale_cycles_ : catch_up_stale_);
    }
  }
  if (mode_ == ControlMode::kServoj) {
    if (!fresh_) {
      for (std::size_t i = 0; i < 6; ++i) {
        servo_q_[i] += servo_qd_[i] * dt;  // no new setpoint this cycle: extrapolate
      }
    }
    fresh_ = false;
    model_.servoj(servo_q_, params_.lookahead_s, params_.gain);
  } else if (mode_ == ControlMode::kForward) {
    run_trajectory(dt);
  }
}

}  // namespace labmm::drivers::sim
