#pragma once
// The Hand-E's fault codes (gFLT, kFLT) in words, and the recovery each one needs.
#include <cstdint>

#include "labmm/core/runtime/messages/gripper_msgs.hpp"

namespace labmm::drivers::gripper {

// gFLT values (Robotiq Hand-E manual, "Gripper status").
inline constexpr std::uint8_t kFaultNone = 0x00;
inline constexpr std::uint8_t kFaultActionDelayed = 0x05;  // activation must finish first
inline constexpr std::uint8_t kFaultNotActivated = 0x07;   // rACT must be set before an action
inline constexpr std::uint8_t kFaultTemperature = 0x08;
inline constexpr std::uint8_t kFaultCommunication = 0x09;  // no communication for 1 s
inline constexpr std::uint8_t kFaultUnderVoltage = 0x0A;
inline constexpr std::uint8_t kFaultAutoReleaseActive = 0x0B;
inline constexpr std::uint8_t kFaultInternal = 0x0C;
inline constexpr std::uint8_t kFaultActivation = 0x0D;
inline constexpr std::uint8_t kFaultOvercurrent = 0x0E;
inline constexpr std::uint8_t kFaultAutoReleaseDone = 0x0F;

// 0x0A-0x0F: cleared only by a rising edge of rACT (reset, then activate).
bool is_major_fault(std::uint8_t gflt);
// A sentence for an operator, e.g. "0x0E overcurrent: ...".
const char* gflt_message(std::uint8_t gflt);
const char* kflt_message(std::uint8_t kflt);
core::runtime::GripperRecovery recovery_for(std::uint8_t gflt);
const char* recovery_message(core::runtime::GripperRecovery r);
const char* error_message(core::runtime::GripperError e);
const char* state_name(core::runtime::GripperState s);
const char* object_name(core::runtime::GripperObject o);
const char* error_name(core::runtime::GripperError e);

}  // namespace labmm::drivers::gripper
