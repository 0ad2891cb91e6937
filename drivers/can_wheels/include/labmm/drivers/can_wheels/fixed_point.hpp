#pragma once
// The Puma's fixed-point formats: signed 16.16 (speed RPM, position revolutions, gains) and
// signed 8.8 (current A, voltage V, temperature C), little-endian on the wire. Conversions
// round to nearest and saturate at the format's range; NaN encodes as 0.
#include <cstdint>

namespace labmm::drivers::can_wheels {

std::int32_t to_q16_16(double value);
double from_q16_16(std::int32_t raw);
std::int16_t to_q8_8(double value);
double from_q8_8(std::int16_t raw);

// Little-endian packing into a payload (no bounds checks: the codec owns the sizes).
void put_le32(std::uint8_t* out, std::int32_t value);
std::int32_t get_le32(const std::uint8_t* in);
void put_le16(std::uint8_t* out, std::int16_t value);
std::int16_t get_le16(const std::uint8_t* in);

}  // namespace labmm::drivers::can_wheels
