#pragma once
// Puma (TI Jaguar-derived) 29-bit identifiers:
//   bits 24-28 device type (motor controller 2), 16-23 manufacturer (2), 10-15 API class,
//   6-9 API index, 0-5 device number (0 broadcast).
// System messages (device type 0, manufacturer 0, class 0) carry their index in bits 6-9.
#include <cstdint>

namespace labmm::drivers::can_wheels {

inline constexpr std::uint32_t kDeviceTypeMotorController = 2;
inline constexpr std::uint32_t kManufacturerPuma = 2;
inline constexpr std::uint8_t kBroadcastDevice = 0;
inline constexpr std::uint8_t kMaxDevice = 63;

enum class ApiClass : std::uint8_t {
  kVoltage = 0,
  kSpeed = 1,
  kVoltageCompensation = 2,
  kPosition = 3,
  kCurrent = 4,
  kStatus = 5,
  kPeriodicStatus = 6,
  kConfiguration = 7,
  kAck = 8,
};

// API indices, one namespace per class (only those the base uses are named).
namespace voltage_api {
inline constexpr std::uint8_t kEnable = 0, kDisable = 1, kSet = 2, kSetRamp = 3;
}
namespace speed_api {
inline constexpr std::uint8_t kEnable = 0, kDisable = 1, kSet = 2, kProportional = 3, kIntegral = 4,
                              kDerivative = 5, kReference = 6;
inline constexpr std::uint8_t kReferenceEncoder = 3;  // quadrature encoder
}  // namespace speed_api
namespace status_api {
inline constexpr std::uint8_t kOutputPercent = 0, kBusVoltage = 1, kCurrent = 2, kTemperature = 3,
                              kPosition = 4, kSpeed = 5, kLimits = 6, kFaults = 7, kPower = 8,
                              kControlMode = 9, kOutputVolts = 10;
}
namespace config_api {
inline constexpr std::uint8_t kBrushes = 0, kEncoderLines = 1, kPotTurns = 2, kBrakeCoast = 3,
                              kLimitMode = 4, kForwardLimit = 5, kReverseLimit = 6,
                              kMaxOutputVoltage = 7, kFaultTime = 8;
}
namespace system_api {
inline constexpr std::uint8_t kHalt = 0, kReset = 1, kDeviceAssign = 2, kDeviceQuery = 3,
                              kHeartbeat = 5, kSync = 6, kResume = 10;
}

inline constexpr std::uint8_t kFaultCurrent = 0x01, kFaultTemperature = 0x02,
                              kFaultBusVoltage = 0x04, kFaultGateDrive = 0x08;
inline constexpr std::uint8_t kModeVoltage = 0, kModeCurrent = 1, kModeSpeed = 2, kModePosition = 3,
                              kModeVoltageCompensation = 4;

constexpr std::uint32_t puma_id(ApiClass api_class, std::uint8_t api_index, std::uint8_t device) {
  return (kDeviceTypeMotorController << 24) | (kManufacturerPuma << 16) |
         ((static_cast<std::uint32_t>(api_class) & 0x3Fu) << 10) |
         ((static_cast<std::uint32_t>(api_index) & 0x0Fu) << 6) | (device & 0x3Fu);
}

constexpr std::uint32_t system_id(std::uint8_t api_index, std::uint8_t device = kBroadcastDevice) {
  return ((static_cast<std::uint32_t>(api_index) & 0x0Fu) << 6) | (device & 0x3Fu);
}

struct PumaIdFields {
  std::uint8_t device_type = 0;
  std::uint8_t manufacturer = 0;
  std::uint8_t api_class = 0;
  std::uint8_t api_index = 0;
  std::uint8_t device = 0;
};

constexpr PumaIdFields split_id(std::uint32_t id) {
  return {static_cast<std::uint8_t>((id >> 24) & 0x1Fu),
          static_cast<std::uint8_t>((id >> 16) & 0xFFu),
          static_cast<std::uint8_t>((id >> 10) & 0x3Fu),
          static_cast<std::uint8_t>((id >> 6) & 0x0Fu), static_cast<std::uint8_t>(id & 0x3Fu)};
}

// The receive filter that passes every Puma motor-controller frame (id & mask == id of class 0).
inline constexpr std::uint32_t kPumaFilterId = puma_id(ApiClass::kVoltage, 0, 0);
inline constexpr std::uint32_t kPumaFilterMask = 0x1FFF0000u;

}  // namespace labmm::drivers::can_wheels
