#include "labmm/drivers/sim/puma/sim_puma_drive.hpp"

#include <cmath>

#include "labmm/drivers/can_wheels/fixed_point.hpp"

namespace labmm::drivers::sim::puma {

using can_wheels::ApiClass;
using can_wheels::PumaMessage;
namespace cw = can_wheels;

SimPumaDrive::SimPumaDrive(const SimPumaDriveParams& params) : params_(params) {
  reset_registers();
}

void SimPumaDrive::reset_registers() {
  for (auto& r : speed_regs_) r = {};
  for (auto& r : config_regs_) r = {};
  // Natural widths of the values a host may read back (power-on values are zero).
  speed_regs_[cw::speed_api::kReference].len = 1;
  speed_regs_[cw::speed_api::kProportional].len = 4;
  speed_regs_[cw::speed_api::kIntegral].len = 4;
  speed_regs_[cw::speed_api::kDerivative].len = 4;
  const std::uint8_t config_len[] = {1, 2, 2, 1, 1, 4, 4, 2, 2};
  for (std::size_t i = 0; i < sizeof(config_len); ++i) config_regs_[i].len = config_len[i];
  mode_ = cw::kModeVoltage;
  enabled_ = false;
  setpoint_rpm_ = 0.0;
}

void SimPumaDrive::power_cycle() {
  reset_registers();
  motor_rpm_ = 0.0;
  motor_rev_ = 0.0;
  current_a_ = 0.0;
  power_flag_ = true;
  halted_ = false;
}

std::uint16_t SimPumaDrive::encoder_lines() const {
  const Register& r = config_regs_[cw::config_api::kEncoderLines];
  return static_cast<std::uint16_t>(cw::get_le16(r.bytes.data()));
}

SimPumaDrive::Register* SimPumaDrive::reg(ApiClass api_class, std::uint8_t index) {
  if (index >= 16) return nullptr;
  if (api_class == ApiClass::kSpeed && index >= cw::speed_api::kProportional &&
      index <= cw::speed_api::kReference) {
    return &speed_regs_[index];
  }
  if (api_class == ApiClass::kConfiguration && index <= cw::config_api::kFaultTime) {
    return &config_regs_[index];
  }
  return nullptr;
}

void SimPumaDrive::answer(ApiClass api_class, std::uint8_t index, const std::uint8_t* payload,
                          std::uint8_t len, core::runtime::CanPort& port) {
  port.try_send(cw::make_frame(api_class, index, params_.device, payload, len));
}

void SimPumaDrive::answer_status(std::uint8_t index, core::runtime::CanPort& port) {
  std::uint8_t p[4] = {};
  std::uint8_t len = 0;
  auto q16 = [&](double v) {
    cw::put_le32(p, cw::to_q16_16(v));
    len = 4;
  };
  auto q8 = [&](double v) {
    cw::put_le16(p, cw::to_q8_8(v));
    len = 2;
  };
  auto u8 = [&](std::uint8_t v) {
    p[0] = v;
    len = 1;
  };
  switch (index) {
    case cw::status_api::kOutputPercent:
      q8(setpoint_rpm_ / params_.max_motor_rpm);
      break;
    case cw::status_api::kBusVoltage:
      q8(params_.bus_voltage_v);
      break;
    case cw::status_api::kCurrent:
      q8(current_a_);
      break;
    case cw::status_api::kTemperature:
      q8(params_.temperature_c);
      break;
    case cw::status_api::kPosition: {
      // The encoder resolves 1/lines of a motor revolution (none before lines are configured).
      const std::uint16_t lines = encoder_lines();
      q16(lines > 0 ? std::floor(motor_rev_ * lines) / lines : 0.0);
      break;
    }
    case cw::status_api::kSpeed:
      q16(encoder_lines() > 0 ? motor_rpm_ : 0.0);
      break;
    case cw::status_api::kLimits:
      u8(0x03);  // both limits "ok" (not tripped)
      break;
    case cw::status_api::kFaults:
      u8(fault_flags_);
      break;
    case cw::status_api::kPower:
      u8(power_flag_ ? 1 : 0);
      break;
    case cw::status_api::kControlMode:
      u8(mode_);
      break;
    case cw::status_api::kOutputVolts:
      q8(params_.bus_voltage_v * setpoint_rpm_ / params_.max_motor_rpm);
      break;
    default:
      return;  // unknown status: a real drive stays silent too
  }
  answer(ApiClass::kStatus, index, p, len, port);
}

void SimPumaDrive::handle_system(std::uint8_t system_index, std::int64_t now_ns) {
  if (silent_) return;
  last_heard_ns_ = now_ns;
  if (system_index == cw::system_api::kHalt) halted_ = true;
  if (system_index == cw::system_api::kResume) halted_ = false;
  if (system_index == cw::system_api::kReset) power_cycle();
}

void SimPumaDrive::handle(const PumaMessage& m, std::int64_t now_ns, core::runtime::CanPort& port) {
  if (silent_) return;
  ++frames_handled_;
  last_heard_ns_ = now_ns;
  if (m.api_class == ApiClass::kStatus) {
    if (m.is_read()) {
      answer_status(m.api_index, port);
    } else if (m.api_index == cw::status_api::kPower && m.data[0] == 1) {
      power_flag_ = false;
    }
    return;
  }
  if (m.api_class == ApiClass::kSpeed) {
    switch (m.api_index) {
      case cw::speed_api::kEnable:
        mode_ = cw::kModeSpeed;
        enabled_ = true;
        halted_ = false;
        setpoint_rpm_ = 0.0;
        if (m.len >= 1) speed_regs_[cw::speed_api::kReference].bytes[0] = m.data[0];
        return;
      case cw::speed_api::kDisable:
        enabled_ = false;
        setpoint_rpm_ = 0.0;
        return;
      case cw::speed_api::kSet: {
        double rpm = 0.0;
        if (m.q16(rpm) && enabled_ && mode_ == cw::kModeSpeed) {
          setpoint_rpm_ = std::fmax(-params_.max_motor_rpm, std::fmin(params_.max_motor_rpm, rpm));
        }
        return;
      }
      default:
        break;
    }
  }
  if (m.api_class == ApiClass::kVoltage && m.api_index == cw::voltage_api::kDisable) {
    enabled_ = false;
    mode_ = cw::kModeVoltage;
    setpoint_rpm_ = 0.0;
    return;
  }
  Register* r = reg(m.api_class, m.api_index);
  if (r == nullptr) return;
  if (m.is_read()) {
    answer(m.api_class, m.api_index, r->bytes.data(), r->len, port);
    return;
  }
  // A write: keep the register's width (a short payload is zero-extended, a long one cut).
  for (std::uint8_t i = 0; i < r->len; ++i) r->bytes[i] = i < m.len ? m.data[i] : 0;
  if (m.api_class == ApiClass::kConfiguration) {
    port.try_send(cw::make_ack(params_.device));
  }
}

void SimPumaDrive::advance(double dt_s, std::int64_t now_ns) {
  if (!(dt_s > 0.0)) return;
  const bool fed = now_ns - last_heard_ns_ <= params_.watchdog_ns;
  const bool driving = enabled_ && mode_ == cw::kModeSpeed && fed && !halted_ && !silent_;
  const double target = driving ? setpoint_rpm_ : 0.0;
  // Exact first-order step, then the acceleration cap.
  const double alpha = 1.0 - std::exp(-dt_s / params_.speed_time_constant_s);
  double delta = (target - motor_rpm_) * alpha;
  const double cap = params_.max_motor_accel_rpmps * dt_s;
  delta = std::fmax(-cap, std::fmin(cap, delta));
  const double before = motor_rpm_;
  motor_rpm_ += delta;
  motor_rev_ += 0.5 * (before + motor_rpm_) * dt_s / 60.0;  // trapezoid: exact for a ramp
  current_a_ = params_.idle_current_a + params_.amps_per_krpm * std::fabs(motor_rpm_) / 1000.0 +
               std::fabs(delta) / dt_s * 1e-4;
}

}  // namespace labmm::drivers::sim::puma
