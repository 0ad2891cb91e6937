#include "labmm/drivers/can_wheels/puma_codec.hpp"

#include "labmm/drivers/can_wheels/fixed_point.hpp"

namespace labmm::drivers::can_wheels {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

CanFrame make_frame(ApiClass api_class, std::uint8_t api_index, std::uint8_t device,
                    const std::uint8_t* payload, std::uint8_t len) {
  CanFrame f;
  f.id = puma_id(api_class, api_index, device);
  f.extended = true;
  f.len = len > 8 ? 8 : len;
  for (std::uint8_t i = 0; i < f.len; ++i) f.data[i] = payload[i];
  return f;
}

CanFrame make_read(ApiClass api_class, std::uint8_t api_index, std::uint8_t device) {
  return make_frame(api_class, api_index, device, nullptr, 0);
}

CanFrame make_status_poll(std::uint8_t status_index, std::uint8_t device) {
  return make_read(ApiClass::kStatus, status_index, device);
}

CanFrame make_write_q16(ApiClass api_class, std::uint8_t api_index, std::uint8_t device,
                        double value) {
  std::uint8_t p[4];
  put_le32(p, to_q16_16(value));
  return make_frame(api_class, api_index, device, p, 4);
}

CanFrame make_write_u16(ApiClass api_class, std::uint8_t api_index, std::uint8_t device,
                        std::uint16_t value) {
  std::uint8_t p[2];
  put_le16(p, static_cast<std::int16_t>(value));
  return make_frame(api_class, api_index, device, p, 2);
}

CanFrame make_write_u8(ApiClass api_class, std::uint8_t api_index, std::uint8_t device,
                       std::uint8_t value) {
  return make_frame(api_class, api_index, device, &value, 1);
}

CanFrame make_speed_set(std::uint8_t device, double motor_rpm) {
  return make_write_q16(ApiClass::kSpeed, speed_api::kSet, device, motor_rpm);
}

CanFrame make_speed_enable(std::uint8_t device, std::uint8_t reference) {
  return make_write_u8(ApiClass::kSpeed, speed_api::kEnable, device, reference);
}

CanFrame make_speed_disable(std::uint8_t device) {
  return make_read(ApiClass::kSpeed, speed_api::kDisable, device);
}

CanFrame make_voltage_disable(std::uint8_t device) {
  return make_read(ApiClass::kVoltage, voltage_api::kDisable, device);
}

CanFrame make_clear_power_flag(std::uint8_t device) {
  return make_write_u8(ApiClass::kStatus, status_api::kPower, device, 1);
}

CanFrame make_ack(std::uint8_t device) {
  return make_read(ApiClass::kAck, 0, device);
}

CanFrame make_system(std::uint8_t system_index, std::uint8_t device) {
  CanFrame f;
  f.id = system_id(system_index, device);
  f.extended = true;
  return f;
}

bool PumaMessage::q16(double& value) const {
  if (len < 4) return false;
  value = from_q16_16(get_le32(data.data()));
  return true;
}

bool PumaMessage::q8(double& value) const {
  if (len < 2) return false;
  value = from_q8_8(get_le16(data.data()));
  return true;
}

bool PumaMessage::u16(std::uint16_t& value) const {
  if (len < 2) return false;
  value = static_cast<std::uint16_t>(get_le16(data.data()));
  return true;
}

bool PumaMessage::u8(std::uint8_t& value) const {
  if (len < 1) return false;
  value = data[0];
  return true;
}

bool parse(const CanFrame& frame, PumaMessage& out) {
  if (!frame.extended || frame.error || frame.remote || frame.len > 8) return false;
  const PumaIdFields f = split_id(frame.id);
  if (f.device_type != kDeviceTypeMotorController || f.manufacturer != kManufacturerPuma) {
    return false;
  }
  if (f.api_class > static_cast<std::uint8_t>(ApiClass::kAck)) return false;
  out.api_class = static_cast<ApiClass>(f.api_class);
  out.api_index = f.api_index;
  out.device = f.device;
  out.len = frame.len;
  out.data = frame.data;
  return true;
}

bool is_system_frame(const CanFrame& frame, std::uint8_t& system_index, std::uint8_t& device) {
  if (!frame.extended || frame.error || frame.remote) return false;
  const PumaIdFields f = split_id(frame.id);
  if (f.device_type != 0 || f.manufacturer != 0 || f.api_class != 0) return false;
  system_index = f.api_index;
  device = f.device;
  return true;
}

double wheel_radps_to_motor_rpm(double wheel_radps, double gear_ratio) {
  return wheel_radps * 60.0 * gear_ratio / kTwoPi;
}

double motor_rpm_to_wheel_radps(double motor_rpm, double gear_ratio) {
  return motor_rpm * kTwoPi / (60.0 * gear_ratio);
}

double motor_rev_to_wheel_rad(double motor_rev, double gear_ratio) {
  return motor_rev * kTwoPi / gear_ratio;
}

}  // namespace labmm::drivers::can_wheels
