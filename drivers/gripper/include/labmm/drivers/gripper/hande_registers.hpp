#pragma once
// The Hand-E's register map (Robotiq 2F / Hand-E manuals, "Control" section). Commands are three
// registers from 0x03E8, status three registers from 0x07D0; byte 0 of a block is the high byte
// of its first register. The SI <-> byte scaling for position, speed and force is here too.
#include <array>
#include <cstdint>
#include <span>

#include "labmm/drivers/gripper/hande_config.hpp"

namespace labmm::drivers::gripper {

inline constexpr std::uint16_t kCommandAddress = 0x03E8;
inline constexpr std::uint16_t kStatusAddress = 0x07D0;
inline constexpr std::uint16_t kBlockRegisters = 3;

using RegisterBlock = std::array<std::uint16_t, kBlockRegisters>;

// Action request (command byte 0) bits.
inline constexpr std::uint8_t kActBit = 0x01;  // rACT: activate
inline constexpr std::uint8_t kGtoBit = 0x08;  // rGTO: go to the requested position
inline constexpr std::uint8_t kAtrBit = 0x10;  // rATR: automatic release

struct HandeCommand {
  bool activate = false;           // rACT
  bool go_to = false;              // rGTO
  bool automatic_release = false;  // rATR
  std::uint8_t position = 0;       // rPR: 0 open .. 255 closed
  std::uint8_t speed = 0;          // rSP
  std::uint8_t force = 0;          // rFR
};

// gSTA values.
inline constexpr std::uint8_t kStaReset = 0;
inline constexpr std::uint8_t kStaActivating = 1;
inline constexpr std::uint8_t kStaActivated = 3;

struct HandeStatus {
  bool activated_echo = false;     // gACT
  bool go_to_echo = false;         // gGTO
  std::uint8_t sta = 0;            // gSTA (bits 4-5)
  std::uint8_t obj = 0;            // gOBJ (bits 6-7)
  std::uint8_t gflt = 0;           // gripper fault, low nibble of byte 2
  std::uint8_t kflt = 0;           // controller fault, high nibble of byte 2
  std::uint8_t position_echo = 0;  // gPR
  std::uint8_t position = 0;       // gPO
  std::uint8_t current = 0;        // gCU, about 10 mA per unit
};

RegisterBlock encode_command(const HandeCommand& c);
HandeCommand decode_command(std::span<const std::uint16_t, kBlockRegisters> r);
RegisterBlock encode_status(const HandeStatus& s);
HandeStatus decode_status(std::span<const std::uint16_t, kBlockRegisters> r);

inline constexpr double kCurrentAmpsPerUnit = 0.010;

// Scaling. Arguments outside the configured range are clamped; validate before (in_range).
std::uint8_t opening_to_byte(const HandeConfig& c, double opening_m);
double byte_to_opening(const HandeConfig& c, std::uint8_t position);
std::uint8_t speed_to_byte(const HandeConfig& c, double speed_mps);
double byte_to_speed(const HandeConfig& c, std::uint8_t speed);
std::uint8_t force_to_byte(const HandeConfig& c, double force_n);
double byte_to_force(const HandeConfig& c, std::uint8_t force);

// Inclusive, with a little slack so that a range end written in millimetres round-trips.
bool in_range(double value, double lo, double hi);

}  // namespace labmm::drivers::gripper
