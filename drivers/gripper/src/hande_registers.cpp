#include "labmm/drivers/gripper/hande_registers.hpp"

#include <algorithm>
#include <cmath>

namespace labmm::drivers::gripper {
namespace {

std::uint16_t pack(std::uint8_t hi, std::uint8_t lo) {
  return static_cast<std::uint16_t>((hi << 8) | lo);
}
std::uint8_t hi(std::uint16_t r) {
  return static_cast<std::uint8_t>(r >> 8);
}
std::uint8_t lo(std::uint16_t r) {
  return static_cast<std::uint8_t>(r & 0xFF);
}

// value in [lo_v, hi_v] -> 0..255, nearest.
std::uint8_t to_byte(double value, double lo_v, double hi_v) {
  if (!(hi_v > lo_v)) return 0;
  const double f = std::clamp((value - lo_v) / (hi_v - lo_v), 0.0, 1.0);
  return static_cast<std::uint8_t>(std::lround(f * 255.0));
}
double from_byte(std::uint8_t b, double lo_v, double hi_v) {
  return lo_v + (hi_v - lo_v) * (static_cast<double>(b) / 255.0);
}

}  // namespace

RegisterBlock encode_command(const HandeCommand& c) {
  std::uint8_t action = 0;
  if (c.activate) action |= kActBit;
  if (c.go_to) action |= kGtoBit;
  if (c.automatic_release) action |= kAtrBit;
  return {pack(action, 0), pack(0, c.position), pack(c.speed, c.force)};
}

HandeCommand decode_command(std::span<const std::uint16_t, kBlockRegisters> r) {
  HandeCommand c;
  const std::uint8_t action = hi(r[0]);
  c.activate = (action & kActBit) != 0;
  c.go_to = (action & kGtoBit) != 0;
  c.automatic_release = (action & kAtrBit) != 0;
  c.position = lo(r[1]);
  c.speed = hi(r[2]);
  c.force = lo(r[2]);
  return c;
}

RegisterBlock encode_status(const HandeStatus& s) {
  std::uint8_t b0 = 0;
  if (s.activated_echo) b0 |= 0x01;
  if (s.go_to_echo) b0 |= 0x08;
  b0 = static_cast<std::uint8_t>(b0 | ((s.sta & 0x3) << 4) | ((s.obj & 0x3) << 6));
  const auto fault = static_cast<std::uint8_t>((s.gflt & 0x0F) | ((s.kflt & 0x0F) << 4));
  return {pack(b0, 0), pack(fault, s.position_echo), pack(s.position, s.current)};
}

HandeStatus decode_status(std::span<const std::uint16_t, kBlockRegisters> r) {
  HandeStatus s;
  const std::uint8_t b0 = hi(r[0]);
  s.activated_echo = (b0 & 0x01) != 0;
  s.go_to_echo = (b0 & 0x08) != 0;
  s.sta = static_cast<std::uint8_t>((b0 >> 4) & 0x3);
  s.obj = static_cast<std::uint8_t>((b0 >> 6) & 0x3);
  const std::uint8_t fault = hi(r[1]);
  s.gflt = static_cast<std::uint8_t>(fault & 0x0F);
  s.kflt = static_cast<std::uint8_t>(fault >> 4);
  s.position_echo = lo(r[1]);
  s.position = hi(r[2]);
  s.current = lo(r[2]);
  return s;
}

// rPR 0 is fully open (stroke), 255 fully closed (0 m).
std::uint8_t opening_to_byte(const HandeConfig& c, double opening_m) {
  return static_cast<std::uint8_t>(255 - to_byte(opening_m, 0.0, c.stroke_m));
}
double byte_to_opening(const HandeConfig& c, std::uint8_t position) {
  return from_byte(static_cast<std::uint8_t>(255 - position), 0.0, c.stroke_m);
}
std::uint8_t speed_to_byte(const HandeConfig& c, double speed_mps) {
  return to_byte(speed_mps, c.speed_min_mps, c.speed_max_mps);
}
double byte_to_speed(const HandeConfig& c, std::uint8_t speed) {
  return from_byte(speed, c.speed_min_mps, c.speed_max_mps);
}
std::uint8_t force_to_byte(const HandeConfig& c, double force_n) {
  return to_byte(force_n, c.force_min_n, c.force_max_n);
}
double byte_to_force(const HandeConfig& c, std::uint8_t force) {
  return from_byte(force, c.force_min_n, c.force_max_n);
}

bool in_range(double value, double lo_v, double hi_v) {
  const double slack = 1e-9 * std::max(1.0, std::abs(hi_v - lo_v));
  return std::isfinite(value) && value >= lo_v - slack && value <= hi_v + slack;
}

}  // namespace labmm::drivers::gripper
