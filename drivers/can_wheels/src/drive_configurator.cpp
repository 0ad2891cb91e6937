#include "labmm/drivers/can_wheels/drive_configurator.hpp"

#include "labmm/drivers/can_wheels/fixed_point.hpp"

namespace labmm::drivers::can_wheels {

using core::runtime::CanFrame;
using core::runtime::CanPort;
using core::runtime::CanStatus;

namespace {

ConfigItem q16_item(ApiClass c, std::uint8_t index, double value) {
  ConfigItem item{c, index, 4, {}};
  put_le32(item.bytes.data(), to_q16_16(value));
  return item;
}

}  // namespace

std::array<ConfigItem, kConfigItemCount> config_items(const BaseConfig& config) {
  ConfigItem reference{ApiClass::kSpeed, speed_api::kReference, 1, {speed_api::kReferenceEncoder}};
  ConfigItem lines{ApiClass::kConfiguration, config_api::kEncoderLines, 2, {}};
  put_le16(lines.bytes.data(), static_cast<std::int16_t>(config.encoder_cpr));
  return {reference, lines, q16_item(ApiClass::kSpeed, speed_api::kProportional, config.speed_kp),
          q16_item(ApiClass::kSpeed, speed_api::kIntegral, config.speed_ki),
          q16_item(ApiClass::kSpeed, speed_api::kDerivative, config.speed_kd)};
}

DriveConfigurator::DriveConfigurator(const BaseConfig& config)
    : config_(config), items_(config_items(config)) {}

void DriveConfigurator::begin(std::int64_t now_ns) {
  attempt_ = 0;
  restart(now_ns);
}

void DriveConfigurator::restart(std::int64_t now_ns) {
  ++attempt_;
  phase_ = Phase::kWrite;
  cursor_ = 0;
  mismatch_ = false;
  deadline_ns_ = now_ns;
  for (auto& d : verified_) d.fill(false);
  mode_ok_.fill(false);
  power_clear_.fill(false);
}

CanFrame DriveConfigurator::write_frame(int action) const {
  const int d = action / kWriteFramesPerDrive;
  const int k = action % kWriteFramesPerDrive;
  const std::uint8_t dev = config_.device[static_cast<std::size_t>(d)];
  if (k == 0) return make_voltage_disable(dev);
  if (k == 1) return make_speed_disable(dev);
  const auto& item = items_[static_cast<std::size_t>((k - 2) / 2)];
  if ((k - 2) % 2 == 0)
    return make_frame(item.api_class, item.api_index, dev, item.bytes.data(), item.len);
  return make_read(item.api_class, item.api_index, dev);
}

CanFrame DriveConfigurator::enable_frame(int action) const {
  const int d = action / kEnableFramesPerDrive;
  const std::uint8_t dev = config_.device[static_cast<std::size_t>(d)];
  switch (action % kEnableFramesPerDrive) {
    case 0:
      return make_system(system_api::kResume, dev);
    case 1:
      return make_clear_power_flag(dev);
    case 2:
      return make_speed_enable(dev, speed_api::kReferenceEncoder);
    case 3:
      return make_speed_set(dev, 0.0);
    case 4:
      return make_status_poll(status_api::kControlMode, dev);
    default:
      return make_status_poll(status_api::kPower, dev);
  }
}

int DriveConfigurator::drive_index(std::uint8_t device) const {
  for (std::size_t i = 0; i < config_.device.size(); ++i) {
    if (config_.device[i] == device) return static_cast<int>(i);
  }
  return -1;
}

bool DriveConfigurator::all_verified() const {
  for (const auto& d : verified_) {
    for (bool v : d) {
      if (!v) return false;
    }
  }
  return true;
}

bool DriveConfigurator::all_confirmed() const {
  for (std::size_t i = 0; i < 4; ++i) {
    if (!mode_ok_[i] || !power_clear_[i]) return false;
  }
  return true;
}

void DriveConfigurator::on_message(const PumaMessage& m) {
  if (m.is_read() || phase_ == Phase::kIdle) return;
  const int d = drive_index(m.device);
  if (d < 0) return;
  const auto di = static_cast<std::size_t>(d);
  if (m.api_class == ApiClass::kStatus && m.api_index == status_api::kControlMode) {
    std::uint8_t mode = 0;
    mode_ok_[di] = m.u8(mode) && mode == kModeSpeed;
    return;
  }
  if (m.api_class == ApiClass::kStatus && m.api_index == status_api::kPower) {
    std::uint8_t flag = 1;
    power_clear_[di] = m.u8(flag) && flag == 0;
    return;
  }
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const ConfigItem& item = items_[i];
    if (m.api_class != item.api_class || m.api_index != item.api_index) continue;
    bool same = m.len == item.len;
    for (std::uint8_t b = 0; same && b < item.len; ++b) same = m.data[b] == item.bytes[b];
    verified_[di][i] = same;
    if (!same) mismatch_ = true;
    return;
  }
}

DriveConfigurator::Result DriveConfigurator::step(CanPort& port, std::int64_t now_ns,
                                                  std::uint32_t& tx_dropped, bool& link_down) {
  if (phase_ == Phase::kIdle) return Result::kDone;
  const std::int64_t wait_ns = config_.config_timeout_periods * config_.control_period_ns;
  const bool waiting = phase_ == Phase::kVerify || phase_ == Phase::kConfirm;
  if (mismatch_ || (waiting && now_ns > deadline_ns_)) {
    ++verify_failures_;
    if (attempt_ >= config_.config_attempts) {
      phase_ = Phase::kIdle;
      return mismatch_ ? Result::kMismatch : Result::kNoAnswer;
    }
    restart(now_ns);
  }
  if (phase_ == Phase::kVerify && all_verified()) {
    phase_ = Phase::kEnable;
    cursor_ = 0;
  }
  if (phase_ == Phase::kConfirm && all_confirmed()) {
    phase_ = Phase::kIdle;
    return Result::kDone;
  }
  if (phase_ == Phase::kWrite || phase_ == Phase::kEnable) {
    const bool writing = phase_ == Phase::kWrite;
    const int total = 4 * (writing ? kWriteFramesPerDrive : kEnableFramesPerDrive);
    for (int sent = 0; sent < config_.config_frames_per_period && cursor_ < total; ++sent) {
      const CanStatus s = port.try_send(writing ? write_frame(cursor_) : enable_frame(cursor_));
      if (s == CanStatus::kNetDown) link_down = true;
      if (s != CanStatus::kOk) {  // resend this frame next period
        ++tx_dropped;
        break;
      }
      ++cursor_;
    }
    if (cursor_ == total) {
      phase_ = writing ? Phase::kVerify : Phase::kConfirm;
      deadline_ns_ = now_ns + wait_ns;
    }
  }
  return Result::kWorking;
}

}  // namespace labmm::drivers::can_wheels
