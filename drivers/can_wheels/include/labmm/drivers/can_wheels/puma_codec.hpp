#pragma once
// Puma frames: builders for what the host sends and a parser for what the drives answer.
//
// Conventions (the Jaguar lineage): a write carries its value; a read is the same identifier
// with no payload, and the drive answers on that identifier with the value. Speeds are motor
// RPM and positions motor revolutions, both 16.16; current, voltages and temperature 8.8; gains
// 16.16; encoder lines a 16-bit count; reference, mode, power and fault flags one byte. Writing
// 1 to the power status clears the drive's power-cycled flag.
#include <array>
#include <cstdint>

#include "labmm/core/runtime/hal/can_port.hpp"
#include "labmm/drivers/can_wheels/puma_ids.hpp"

namespace labmm::drivers::can_wheels {

using core::runtime::CanFrame;

// Any Puma frame: identifier plus payload.
CanFrame make_frame(ApiClass api_class, std::uint8_t api_index, std::uint8_t device,
                    const std::uint8_t* payload, std::uint8_t len);
// A read request (zero-length) of any value, e.g. a status poll or a configuration read-back.
CanFrame make_read(ApiClass api_class, std::uint8_t api_index, std::uint8_t device);
CanFrame make_status_poll(std::uint8_t status_index, std::uint8_t device);

CanFrame make_speed_set(std::uint8_t device, double motor_rpm);
CanFrame make_speed_enable(std::uint8_t device, std::uint8_t reference);
CanFrame make_speed_disable(std::uint8_t device);
CanFrame make_voltage_disable(std::uint8_t device);
CanFrame make_write_q16(ApiClass api_class, std::uint8_t api_index, std::uint8_t device,
                        double value);
CanFrame make_write_u16(ApiClass api_class, std::uint8_t api_index, std::uint8_t device,
                        std::uint16_t value);
CanFrame make_write_u8(ApiClass api_class, std::uint8_t api_index, std::uint8_t device,
                       std::uint8_t value);
CanFrame make_clear_power_flag(std::uint8_t device);
CanFrame make_ack(std::uint8_t device);
// System messages: heartbeat (broadcast keeps every drive's own watchdog fed), halt, resume.
CanFrame make_system(std::uint8_t system_index, std::uint8_t device = kBroadcastDevice);

// A parsed Puma motor-controller frame (device type 2, manufacturer 2, 29-bit, data).
struct PumaMessage {
  ApiClass api_class = ApiClass::kVoltage;
  std::uint8_t api_index = 0;
  std::uint8_t device = 0;
  std::uint8_t len = 0;
  std::array<std::uint8_t, 8> data{};

  bool is_read() const { return len == 0; }
  // Typed payload readers; false when the payload is too short for the type.
  bool q16(double& value) const;
  bool q8(double& value) const;
  bool u16(std::uint16_t& value) const;
  bool u8(std::uint8_t& value) const;
};

// False for anything that is not a Puma motor-controller data frame (11-bit, error, remote,
// another device type or manufacturer): the bus may carry other traffic.
bool parse(const CanFrame& frame, PumaMessage& out);
bool is_system_frame(const CanFrame& frame, std::uint8_t& system_index, std::uint8_t& device);

// Motor RPM <-> wheel rad/s through the gear (wheel rad/s x 60 x gear / 2 pi).
double wheel_radps_to_motor_rpm(double wheel_radps, double gear_ratio);
double motor_rpm_to_wheel_radps(double motor_rpm, double gear_ratio);
double motor_rev_to_wheel_rad(double motor_rev, double gear_ratio);

}  // namespace labmm::drivers::can_wheels
