#include "labmm/drivers/can_wheels/fixed_point.hpp"

#include <cmath>
#include <limits>

namespace labmm::drivers::can_wheels {

namespace {

template <typename Int>
Int to_fixed(double value, double one) {
  if (std::isnan(value)) return 0;
  const double scaled = std::nearbyint(value * one);
  constexpr auto lo = static_cast<double>(std::numeric_limits<Int>::min());
  constexpr auto hi = static_cast<double>(std::numeric_limits<Int>::max());
  if (scaled <= lo) return std::numeric_limits<Int>::min();
  if (scaled >= hi) return std::numeric_limits<Int>::max();
  return static_cast<Int>(scaled);
}

}  // namespace

std::int32_t to_q16_16(double value) {
  return to_fixed<std::int32_t>(value, 65536.0);
}
double from_q16_16(std::int32_t raw) {
  return static_cast<double>(raw) / 65536.0;
}
std::int16_t to_q8_8(double value) {
  return to_fixed<std::int16_t>(value, 256.0);
}
double from_q8_8(std::int16_t raw) {
  return static_cast<double>(raw) / 256.0;
}

void put_le32(std::uint8_t* out, std::int32_t value) {
  const auto u = static_cast<std::uint32_t>(value);
  out[0] = static_cast<std::uint8_t>(u);
  out[1] = static_cast<std::uint8_t>(u >> 8);
  out[2] = static_cast<std::uint8_t>(u >> 16);
  out[3] = static_cast<std::uint8_t>(u >> 24);
}

std::int32_t get_le32(const std::uint8_t* in) {
  const std::uint32_t u =
      static_cast<std::uint32_t>(in[0]) | (static_cast<std::uint32_t>(in[1]) << 8) |
      (static_cast<std::uint32_t>(in[2]) << 16) | (static_cast<std::uint32_t>(in[3]) << 24);
  return static_cast<std::int32_t>(u);
}

void put_le16(std::uint8_t* out, std::int16_t value) {
  const auto u = static_cast<std::uint16_t>(value);
  out[0] = static_cast<std::uint8_t>(u);
  out[1] = static_cast<std::uint8_t>(u >> 8);
}

std::int16_t get_le16(const std::uint8_t* in) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(in[0] | (in[1] << 8)));
}

}  // namespace labmm::drivers::can_wheels
