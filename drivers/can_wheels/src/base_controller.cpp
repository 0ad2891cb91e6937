#include "labmm/drivers/can_wheels/base_controller.hpp"

#include <cmath>

namespace labmm::drivers::can_wheels {

using core::runtime::BaseMode;
using core::runtime::CanFrame;
using core::runtime::CanStatus;
namespace rt = core::runtime;

BaseController::BaseController(rt::CanPort& port, const BaseConfig& config)
    : port_(port),
      config_(config),
      kinematics_(config.geometry),
      configurator_(config),
      limiter_(config.max_wheel_accel_radps2, static_cast<double>(config.control_period_ns) * 1e-9),
      odometry_(kinematics_) {}

void BaseController::start(std::int64_t now_ns) {
  started_ = true;
  need_config_ = true;
  state_.stamp_ns = now_ns;
}

void BaseController::set_safety(const rt::BaseSafetyMsg& safety) {
  estop_pressed_ = safety.estop_pressed;
  if (safety.estop_pressed) estop_latched_ = true;
  if (safety.enable_requests != enable_requests_seen_) {
    enable_requests_seen_ = safety.enable_requests;
    enable_requested_ = true;
  }
}

int BaseController::drive_index(std::uint8_t device) const {
  for (std::size_t i = 0; i < config_.device.size(); ++i) {
    if (config_.device[i] == device) return static_cast<int>(i);
  }
  return -1;
}

CanStatus BaseController::send(const CanFrame& frame) {
  const CanStatus s = port_.try_send(frame);
  if (s == CanStatus::kOk) return s;
  ++state_.tx_dropped;
  if (s == CanStatus::kNetDown && !link_down_) {
    link_down_ = true;
    need_config_ = true;
    ++state_.link_downs;
  }
  return s;
}

void BaseController::drain(std::int64_t now_ns) {
  CanFrame frame;
  for (int i = 0; i < kMaxFramesPerDrain; ++i) {
    const CanStatus s = port_.try_receive(frame);
    if (s == CanStatus::kOk) {
      handle_frame(frame, now_ns);
      continue;
    }
    if (s == CanStatus::kNetDown && !link_down_) {
      link_down_ = true;
      need_config_ = true;
      ++state_.link_downs;
    }
    break;
  }
}

void BaseController::handle_frame(const CanFrame& frame, std::int64_t now_ns) {
  ++state_.rx_frames;
  if (frame.error) {
    if ((frame.id & kCanErrorBusOff) != 0) {
      if (!bus_off_) ++state_.bus_offs;
      bus_off_ = true;
      bus_off_since_ns_ = now_ns;
      need_config_ = true;
    }
    if ((frame.id & kCanErrorRestarted) != 0 && (frame.id & kCanErrorBusOff) == 0) {
      bus_off_ = false;
    }
    return;
  }
  PumaMessage m;
  if (!parse(frame, m) || m.is_read()) return;
  // A drive answering proves the bus works again, should the restarted frame be missed.
  if (bus_off_ && now_ns - bus_off_since_ns_ >= config_.bus_off_min_wait_ns) bus_off_ = false;
  if (configurator_.active()) configurator_.on_message(m);
  handle_message(m, now_ns);
}

void BaseController::handle_message(const PumaMessage& m, std::int64_t now_ns) {
  const int d = drive_index(m.device);
  if (d < 0 || m.api_class != ApiClass::kStatus) return;
  const auto i = static_cast<std::size_t>(d);
  const double sign = config_.direction[i] < 0 ? -1.0 : 1.0;
  double value = 0.0;
  std::uint8_t flags = 0;
  switch (m.api_index) {
    case status_api::kSpeed:
      if (!m.q16(value)) return;
      state_.wheel_speed_radps[i] = sign * motor_rpm_to_wheel_radps(value, config_.gear_ratio);
      state_.feedback_stamp_ns[i] = now_ns;
      break;
    case status_api::kPosition:
      if (!m.q16(value)) return;
      position_rad_[i] = sign * motor_rev_to_wheel_rad(value, config_.gear_ratio);
      state_.wheel_position_rad[i] = position_rad_[i];
      position_fresh_[i] = true;
      state_.feedback_stamp_ns[i] = now_ns;
      break;
    case status_api::kCurrent:
      if (m.q8(value)) state_.current_a[i] = value;
      break;
    case status_api::kBusVoltage:
      if (m.q8(value)) state_.bus_voltage_v[i] = value;
      break;
    case status_api::kTemperature:
      if (m.q8(value)) state_.temperature_c[i] = value;
      break;
    case status_api::kFaults:
      if (m.u8(flags)) state_.drive_fault_flags[i] = flags;
      break;
    case status_api::kPower:
      // While configuring, the configurator owns the flag (it clears it and reads it back).
      if (m.u8(flags) && flags != 0 && !configurator_.active() && !need_config_) {
        ++state_.power_cycles;
        need_config_ = true;
      }
      break;
    default:
      break;
  }
}

bool BaseController::feedback_stale(std::int64_t now_ns) const {
  for (const std::int64_t stamp : state_.feedback_stamp_ns) {
    if (now_ns - stamp > config_.feedback_stale_ns) return true;
  }
  return false;
}

BaseMode BaseController::select_mode(std::int64_t now_ns) {
  if (!started_) return BaseMode::kIdle;
  if (estop_pressed_) estop_latched_ = true;
  if (enable_requested_) {
    // A request while the button is still pressed is void: re-enable after releasing it.
    if (estop_latched_ && !estop_pressed_) {
      estop_latched_ = false;
      need_config_ = true;
    }
    if (config_failed_) {
      config_failed_ = false;
      need_config_ = true;
    }
    enable_requested_ = false;
  }
  if (state_.mode == BaseMode::kRunning && !need_config_ && feedback_stale(now_ns)) {
    stale_ = true;
    ++state_.stale_faults;
  }
  if (stale_ && !feedback_stale(now_ns)) {
    stale_ = false;  // every drive answers again: it may have reset, so reconfigure
    need_config_ = true;
  }
  if (estop_latched_) return BaseMode::kEstop;
  if (link_down_) return BaseMode::kLinkDown;
  if (bus_off_) return BaseMode::kBusOff;
  if (config_failed_) return BaseMode::kFault;
  if (stale_) return BaseMode::kStaleFeedback;
  if (need_config_ || configurator_.active()) return BaseMode::kConfiguring;
  return BaseMode::kRunning;
}

void BaseController::enter(BaseMode mode, std::int64_t now_ns) {
  limiter_.reset();
  command_timed_out_ = true;  // a watchdog stop counts only when a fresh stream goes stale
  if (mode == BaseMode::kConfiguring) {
    configurator_.begin(now_ns);
    need_config_ = false;
    odometry_.invalidate();
    position_fresh_.fill(false);
  } else if (mode == BaseMode::kEstop) {
    send_stop();
  } else if (mode != BaseMode::kRunning && mode != BaseMode::kIdle) {
    need_config_ = true;  // whatever interrupted, the drives are reconfigured afterwards
  }
  state_.setpoint_radps.fill(0.0);
  state_.mode = mode;
}

void BaseController::send_setpoints(const core::robot::WheelSpeeds& wheel_radps) {
  for (std::size_t i = 0; i < config_.device.size(); ++i) {
    const double sign = config_.direction[i] < 0 ? -1.0 : 1.0;
    send(make_speed_set(config_.device[i],
                        sign * wheel_radps_to_motor_rpm(wheel_radps[i], config_.gear_ratio)));
    state_.setpoint_radps[i] = wheel_radps[i];
  }
}

void BaseController::send_polls() {
  static constexpr std::uint8_t kAux[] = {status_api::kCurrent, status_api::kBusVoltage,
                                          status_api::kTemperature, status_api::kFaults};
  for (const std::uint8_t dev : config_.device) {
    send(make_status_poll(status_api::kSpeed, dev));
    send(make_status_poll(status_api::kPosition, dev));
  }
  send(make_status_poll(status_api::kPower, config_.device[power_rr_]));
  power_rr_ = (power_rr_ + 1) % config_.device.size();
  send(make_status_poll(kAux[(aux_rr_ / 4) % 4], config_.device[aux_rr_ % 4]));
  aux_rr_ = (aux_rr_ + 1) % 16;
}

void BaseController::send_stop() {
  send(make_system(system_api::kHalt));
  for (const std::uint8_t dev : config_.device) {
    send(make_speed_set(dev, 0.0));
    send(make_speed_disable(dev));
  }
}

void BaseController::update_odometry(std::int64_t now_ns) {
  odometry_.set_velocity(state_.wheel_speed_radps);
  for (const bool fresh : position_fresh_) {
    if (!fresh) return;
  }
  odometry_.update(position_rad_, now_ns);
  position_fresh_.fill(false);
}

void BaseController::run_running(std::int64_t now_ns) {
  const std::int64_t age_ns = now_ns - command_.stamp_ns;
  const bool timed_out = age_ns > config_.watchdog_periods * config_.control_period_ns;
  if (timed_out && !command_timed_out_) ++state_.watchdog_stops;
  command_timed_out_ = timed_out;
  core::robot::WheelSpeeds target{};
  if (!timed_out) {
    target = kinematics_.wheel_speeds({command_.vx_mps, command_.vy_mps, command_.omega_radps});
  }
  state_.saturation_scale =
      core::robot::MecanumKinematics::saturate(target, config_.max_wheel_radps);
  send_setpoints(limiter_.step(target));
  send(make_system(system_api::kHeartbeat));
  send_polls();
  if (timed_out) {
    state_.faults |= rt::kBaseFaultCommandTimeout;
  }
}

void BaseController::hold_safe(std::int64_t now_ns) {
  limiter_.reset();
  if (state_.mode == BaseMode::kRunning || state_.mode == BaseMode::kStaleFeedback) {
    send_setpoints({});
  }
  state_.setpoint_radps.fill(0.0);
  state_.stamp_ns = now_ns;
}

void BaseController::step(std::int64_t now_ns) {
  drain(now_ns);
  const BaseMode mode = select_mode(now_ns);
  if (mode != state_.mode) enter(mode, now_ns);
  state_.faults = 0;
  switch (mode) {
    case BaseMode::kIdle:
      break;
    case BaseMode::kEstop:
    case BaseMode::kFault:
      // Drives stay disabled; keep their watchdogs fed and their feedback visible.
      send(make_system(system_api::kHeartbeat));
      send_polls();
      break;
    case BaseMode::kLinkDown:
      // The port reopens itself once the interface is up; a heartbeat getting out proves it.
      if (port_.try_send(make_system(system_api::kHeartbeat)) == CanStatus::kOk) link_down_ = false;
      break;
    case BaseMode::kBusOff:
      // Nothing to send while bus-off; after the minimum wait one poll a period asks whether
      // the bus is back (in case the restarted error frame is not delivered).
      if (now_ns - bus_off_since_ns_ >= config_.bus_off_min_wait_ns) {
        send(make_status_poll(status_api::kPower, config_.device[power_rr_]));
        power_rr_ = (power_rr_ + 1) % config_.device.size();
      }
      break;
    case BaseMode::kStaleFeedback:
      send_setpoints({});
      send(make_system(system_api::kHeartbeat));
      send_polls();
      break;
    case BaseMode::kConfiguring: {
      send(make_system(system_api::kHeartbeat));
      bool link_down = false;
      std::uint32_t dropped = 0;
      const auto r = configurator_.step(port_, now_ns, dropped, link_down);
      state_.tx_dropped += dropped;
      if (link_down && !link_down_) {
        link_down_ = true;
        need_config_ = true;
        ++state_.link_downs;
      }
      if (r == DriveConfigurator::Result::kDone) {
        ++state_.configurations;
        state_.feedback_stamp_ns.fill(now_ns);  // staleness counts from the first set-point
      } else if (r == DriveConfigurator::Result::kMismatch) {
        config_failed_ = true;
      } else if (r == DriveConfigurator::Result::kNoAnswer) {
        stale_ = true;  // wait until every drive answers, then configure again
        ++state_.stale_faults;
      }
      state_.verify_failures = configurator_.verify_failures();
      break;
    }
    case BaseMode::kRunning:
      run_running(now_ns);
      update_odometry(now_ns);
      break;
  }
  if (estop_latched_) state_.faults |= rt::kBaseFaultEstop;
  if (link_down_) state_.faults |= rt::kBaseFaultLinkDown;
  if (bus_off_) state_.faults |= rt::kBaseFaultBusOff;
  if (config_failed_) state_.faults |= rt::kBaseFaultConfigFailed;
  if (stale_) state_.faults |= rt::kBaseFaultStaleFeedback;
  for (const std::uint8_t f : state_.drive_fault_flags) {
    if (f != 0) state_.faults |= rt::kBaseFaultDrive;
  }
  state_.stamp_ns = now_ns;
}

}  // namespace labmm::drivers::can_wheels
