#include "labmm/drivers/gripper/hande_driver.hpp"

#include <cmath>

#include "labmm/drivers/gripper/hande_faults.hpp"

namespace labmm::drivers::gripper {

namespace rt = core::runtime;
using rt::GripperCommandResult;
using rt::GripperError;
using rt::GripperState;

namespace {

rt::RegisterRequest write_request(const RegisterBlock& block) {
  rt::RegisterRequest r;
  r.op = rt::RegisterOp::kWriteMultiple;
  r.address = kCommandAddress;
  r.count = kBlockRegisters;
  for (std::size_t i = 0; i < block.size(); ++i) r.values[i] = block[i];
  return r;
}

rt::RegisterRequest status_request() {
  rt::RegisterRequest r;
  r.op = rt::RegisterOp::kReadHolding;
  r.address = kStatusAddress;
  r.count = kBlockRegisters;
  return r;
}

}  // namespace

HandeDriver::HandeDriver(rt::RegisterPort& port, const HandeConfig& config)
    : port_(port), config_(config) {}

void HandeDriver::begin_command(Phase first) {
  phase_ = first;
  deadline_ns_ = 0;
  ++status_.command_seq;
  status_.command_result = GripperCommandResult::kPending;
  status_.error = GripperError::kNone;
}

void HandeDriver::activate() {
  begin_command(Phase::kResetWrite);
  derive_state();
}

bool HandeDriver::move(double opening_m, double speed_mps, double force_n) {
  if (!in_range(opening_m, 0.0, config_.stroke_m) ||
      !in_range(speed_mps, config_.speed_min_mps, config_.speed_max_mps) ||
      !in_range(force_n, config_.force_min_n, config_.force_max_n)) {
    return false;
  }
  const bool activating = phase_ == Phase::kResetWrite || phase_ == Phase::kResetConfirm ||
                          phase_ == Phase::kActivateWrite || phase_ == Phase::kActivateWait;
  begin_command(Phase::kMoveWrite);
  if (activating || (have_status_ && raw_.sta != kStaActivated)) {
    // Fail here instead of letting the gripper answer 0x05 / 0x07: the caller learns why.
    finish(GripperCommandResult::kFailed, GripperError::kNotActivated);
    return true;
  }
  move_ = HandeCommand{};
  move_.activate = true;
  move_.go_to = true;
  move_.position = opening_to_byte(config_, opening_m);
  move_.speed = speed_to_byte(config_, speed_mps);
  move_.force = force_to_byte(config_, force_n);
  // The fingers may have to cross the whole stroke at the slowest byte-rounded speed.
  const double travel_s = config_.stroke_m / byte_to_speed(config_, move_.speed);
  deadline_ns_ = static_cast<std::int64_t>(std::ceil(travel_s * 1e9)) +
                 config_.motion_timeout_margin_ns;  // relative until the write completes
  derive_state();
  return true;
}

bool HandeDriver::apply(const rt::GripperCommandMsg& command) {
  switch (command.kind) {
    case rt::GripperCommandKind::kNone:
      return true;
    case rt::GripperCommandKind::kActivate:
      activate();
      return true;
    case rt::GripperCommandKind::kMove:
      return move(command.opening_m, command.speed_mps, command.force_n);
  }
  return false;
}

void HandeDriver::step(std::int64_t now_ns) {
  if (port_.busy()) {
    rt::RegisterReply reply;
    if (port_.try_complete(reply, now_ns)) {
      if (abandoned_) {
        abandoned_ = false;  // the watchdog already reported this exchange
      } else {
        on_reply(reply, now_ns);
      }
    } else if (!abandoned_ && now_ns - started_ns_ > config_.exchange_timeout_ns) {
      // The port itself is stuck (its own timeout should have fired first).
      abandoned_ = true;
      ++status_.timeouts;
      on_link_failure(now_ns);
    }
  }
  check_deadline(now_ns);
  if (!port_.busy()) start_next(now_ns);
}

void HandeDriver::start(const rt::RegisterRequest& request, std::int64_t now_ns) {
  in_flight_ = request;
  in_flight_seq_ = status_.command_seq;
  started_ns_ = now_ns;
  port_.try_start(request, now_ns);
}

void HandeDriver::start_next(std::int64_t now_ns) {
  switch (phase_) {
    case Phase::kResetWrite:
      attempts_ = 0;
      start(write_request(encode_command(HandeCommand{})), now_ns);
      return;
    case Phase::kActivateWrite: {
      HandeCommand c;
      c.activate = true;
      attempts_ = 0;
      start(write_request(encode_command(c)), now_ns);
      return;
    }
    case Phase::kMoveWrite:
      attempts_ = 0;
      start(write_request(encode_command(move_)), now_ns);
      return;
    default:
      break;
  }
  if (now_ns >= next_poll_ns_) {
    next_poll_ns_ = now_ns + config_.poll_period_ns;
    attempts_ = 0;
    start(status_request(), now_ns);
  }
}

void HandeDriver::count(rt::RegisterStatus status) {
  switch (status) {
    case rt::RegisterStatus::kOk:
      ++status_.exchanges_ok;
      break;
    case rt::RegisterStatus::kException:
      ++status_.exceptions;
      break;
    case rt::RegisterStatus::kCrcError:
    case rt::RegisterStatus::kBadResponse:
      ++status_.crc_errors;
      break;
    case rt::RegisterStatus::kTimeout:
      ++status_.timeouts;
      break;
    case rt::RegisterStatus::kIoError:
      ++status_.io_errors;
      break;
  }
}

void HandeDriver::on_reply(const rt::RegisterReply& reply, std::int64_t now_ns) {
  count(reply.status);
  const bool is_read = in_flight_.op == rt::RegisterOp::kReadHolding;
  if (!is_read && in_flight_seq_ != status_.command_seq) {
    // The write of a command that a newer one replaced: neither advance the new command's phase
    // nor retry it. The new command's own write goes out next.
    return;
  }
  switch (reply.status) {
    case rt::RegisterStatus::kOk:
      link_down_ = false;
      if (!is_read) {
        on_write_done(now_ns);
      } else if (reply.count >= kBlockRegisters) {
        on_status(decode_status(std::span<const std::uint16_t, kBlockRegisters>(reply.values.data(),
                                                                                kBlockRegisters)),
                  now_ns);
      }
      return;
    case rt::RegisterStatus::kException:
      // The gripper answered, so the link is up; the request itself is wrong. No retry.
      link_down_ = false;
      if (!is_read && status_.command_result == GripperCommandResult::kPending) {
        finish(GripperCommandResult::kFailed, GripperError::kException);
      } else {
        status_.error = GripperError::kException;
      }
      derive_state();
      return;
    default:
      break;  // timeouts, corrupted answers, device errors: re-send
  }
  if (attempts_ < config_.max_retries) {
    // Writes are idempotent here (the whole command block), so a re-send is safe.
    ++attempts_;
    ++status_.retries;
    const rt::RegisterRequest again = in_flight_;
    start(again, now_ns);
    return;
  }
  on_link_failure(now_ns);
}

void HandeDriver::on_write_done(std::int64_t now_ns) {
  switch (phase_) {
    case Phase::kResetWrite:
      phase_ = Phase::kResetConfirm;
      deadline_ns_ = now_ns + config_.activation_timeout_ns;
      next_poll_ns_ = now_ns;
      break;
    case Phase::kActivateWrite:
      phase_ = Phase::kActivateWait;
      deadline_ns_ = now_ns + config_.activation_timeout_ns;
      next_poll_ns_ = now_ns;
      break;
    case Phase::kMoveWrite:
      phase_ = Phase::kMoveWait;
      deadline_ns_ += now_ns;  // the motion allowance was stored relative in move()
      next_poll_ns_ = now_ns;
      break;
    default:
      break;
  }
  derive_state();
}

void HandeDriver::on_status(const HandeStatus& s, std::int64_t now_ns) {
  raw_ = s;
  have_status_ = true;
  status_.stamp_ns = now_ns;
  status_.activated = s.sta == kStaActivated;
  status_.object = static_cast<rt::GripperObject>(s.obj);
  status_.holding = status_.object == rt::GripperObject::kContactClosing;
  status_.opening_m = byte_to_opening(config_, s.position);
  status_.requested_opening_m = byte_to_opening(config_, s.position_echo);
  status_.current_a = kCurrentAmpsPerUnit * s.current;
  status_.fault_gflt = s.gflt;
  status_.fault_kflt = s.kflt;
  status_.recovery = recovery_for(s.gflt);

  switch (phase_) {
    case Phase::kResetConfirm:
      if (!s.activated_echo && s.sta == kStaReset) phase_ = Phase::kActivateWrite;
      break;
    case Phase::kActivateWait:
      if (s.sta == kStaActivated) {
        finish(GripperCommandResult::kDone, GripperError::kNone);
      } else if (is_major_fault(s.gflt)) {
        finish(GripperCommandResult::kFailed, GripperError::kFault);
      }
      break;
    case Phase::kMoveWait:
      if (s.gflt != kFaultNone) {
        finish(GripperCommandResult::kFailed, GripperError::kFault);
      } else if (s.go_to_echo && s.position_echo == move_.position && s.obj != 0) {
        // gOBJ of an earlier move stays until the gripper takes the new request: only trust it
        // once gPR echoes what was asked.
        finish(GripperCommandResult::kDone, GripperError::kNone);
      }
      break;
    default:
      break;
  }
  derive_state();
}

void HandeDriver::on_link_failure(std::int64_t now_ns) {
  attempts_ = 0;
  link_down_ = true;
  next_poll_ns_ = now_ns + config_.poll_period_ns;  // keep trying, at the poll rate
  if (status_.command_result == GripperCommandResult::kPending) {
    finish(GripperCommandResult::kFailed, GripperError::kNoAnswer);
  } else {
    status_.error = GripperError::kNoAnswer;
  }
  derive_state();
}

void HandeDriver::check_deadline(std::int64_t now_ns) {
  const bool activation_wait = phase_ == Phase::kResetConfirm || phase_ == Phase::kActivateWait;
  const bool motion_wait = phase_ == Phase::kMoveWait;
  if ((activation_wait || motion_wait) && now_ns > deadline_ns_) {
    finish(GripperCommandResult::kFailed,
           activation_wait ? GripperError::kActivationTimeout : GripperError::kMotionTimeout);
    derive_state();
  }
}

void HandeDriver::finish(GripperCommandResult result, GripperError error) {
  phase_ = Phase::kIdle;
  status_.command_result = result;
  status_.error = error;
}

void HandeDriver::derive_state() {
  GripperState s = GripperState::kReady;
  if (link_down_) {
    s = GripperState::kNoAnswer;
  } else if (phase_ == Phase::kResetWrite || phase_ == Phase::kResetConfirm ||
             phase_ == Phase::kActivateWrite || phase_ == Phase::kActivateWait) {
    s = GripperState::kActivating;
  } else if (!have_status_) {
    s = GripperState::kUnknown;
  } else if (raw_.gflt != kFaultNone) {
    s = GripperState::kFault;
  } else if (raw_.sta == kStaActivating) {
    s = GripperState::kActivating;
  } else if (raw_.sta != kStaActivated) {
    s = GripperState::kInactive;
  } else if (phase_ == Phase::kMoveWrite || phase_ == Phase::kMoveWait ||
             (raw_.go_to_echo && raw_.obj == 0)) {
    s = GripperState::kMoving;
  }
  status_.state = s;
}

}  // namespace labmm::drivers::gripper
