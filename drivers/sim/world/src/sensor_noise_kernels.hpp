#pragma once
// FastSensorNoise's kernels, shared by its three paths (internal to drivers/sim/world): the
// normal deviate's table, the hash, the per-row parameters and the portable per-value code,
// which every lane of the AVX-512 (sensor_noise_avx512.cpp) and AVX2 (sensor_noise_avx2.cpp)
// paths computes alike, so all three give the same bytes.
#include <algorithm>
#include <array>
#include <cstdint>

namespace labmm::drivers::sim::world::noise {

// The 16-point distribution a nibble picks: ±{2, 5, 7, 15, 16, 22, 30, 50}. Chosen (a search
// over integers ≤ 63, so that two sums of two fit a signed byte) for the sum of four: mean 0,
// variance 2221.5, kurtosis 3 + (3.0044 − 3)/4 = 3.001, P(|z| > 2) 0.0454 and P(|z| > 3)
// 0.00272 (the normal's 0.0455, 0.0027), CDF within 0.0034 of Φ with continuity correction
// (the Irwin–Hall sum of eight nibbles used before: 0.0035 and kurtosis 2.85, from 32 bits).
constexpr std::array<std::int8_t, 16> kNormalTable = {-50, -30, -22, -16, -15, -7, -5, -2,
                                                      2,   5,   7,   15,  16,  22, 30, 50};

// One round of a 32-bit integer hash (xorshift-multiply, "lowbias32"'s constants) over an index
// keyed multiplicatively (k0 odd): the inputs i·k0 + k1 are a different arithmetic progression
// for every frame, not a shifted copy of another frame's (with a single additive key, frame b
// would be frame a shifted by some index). 32-bit multiplies vectorise (vpmulld).
constexpr std::uint32_t kMix1 = 0x7FEB352DU;
constexpr std::uint32_t kMix2 = 0x846CA68BU;
inline std::uint32_t hash32_once(std::uint32_t i, std::uint32_t k0, std::uint32_t k1) {
  std::uint32_t x = i * k0 + k1;
  x ^= x >> 16U;
  x *= kMix1;
  x ^= x >> 15U;
  x *= kMix2;
  x ^= x >> 16U;
  return x;
}

// A byte's two nibbles' table values summed (the portable path's lookup: two per deviate, not
// four; the same integers as the vector paths' nibble sums).
constexpr std::array<std::int16_t, 256> kByteSums = [] {
  std::array<std::int16_t, 256> t{};
  for (std::size_t b = 0; b < t.size(); ++b) {
    t[b] = static_cast<std::int16_t>(kNormalTable[b & 0xFU] + kNormalTable[b >> 4U]);
  }
  return t;
}();

// The normal deviate of 16 random bits, in units of 1 / kNormalSumSd (|n| ≤ 200).
inline int normal16(std::uint32_t bits) {
  return kByteSums[bits & 0xFFU] + kByteSums[(bits >> 8U) & 0xFFU];
}

// vpmulhrsw of one lane: round(a·b / 2^15), halves up.
inline int mulhrs(int a, int b) {
  return (a * b + 0x4000) >> 15;
}

// Everything a colour row needs besides its pixels.
struct ColourRow {
  const std::int32_t* column_c;  // the factor's column part per value of the row, in 2^-ps
  std::int32_t a_row;            // the factor's row part, in 2^-ps
  std::int32_t bias_q;           // bias · 2^ps + the half for rounding
  int ps;                        // photometric shift
  const std::int16_t* sigma_q;   // σ(level) / kNormalSumSd · 2^(8 + g)
  int g;                         // noise shift
  std::uint32_t first;           // the row's first value's index in the image
  std::uint32_t k0;
  std::uint32_t k1;
};

// One colour value, as every lane of the vector paths computes it.
inline std::uint8_t colour_value(std::uint8_t in, int i, std::uint32_t pair_hash,
                                 const ColourRow& r) {
  // Photometric in 32-bit fixed point: level = round(in · factor + bias), half up (the shift's
  // choice keeps every term within int32: no wrap-around in any path).
  const std::int32_t t = (in * (r.a_row - r.column_c[i]) + r.bias_q) >> r.ps;
  const int level = std::clamp(t, 0, 255);
  // Noise: the value's half of its pair's hash (even index: low half).
  const std::uint32_t bits =
      (r.first + static_cast<std::uint32_t>(i)) & 1U ? pair_hash >> 16U : pair_hash & 0xFFFFU;
  const int noise = mulhrs(normal16(bits) * 128, r.sigma_q[level]);
  const int half = r.g > 0 ? 1 << (r.g - 1) : 0;
  return static_cast<std::uint8_t>(std::clamp(level + ((noise + half) >> r.g), 0, 255));
}

// Values [from, to) of a colour row, one at a time (any x86-64, and the vector path's edges).
inline void colour_span(std::uint8_t* row, int from, int to, const ColourRow& r) {
  std::uint32_t h = 0;
  for (int i = from; i < to; ++i) {
    const std::uint32_t index = r.first + static_cast<std::uint32_t>(i);
    if (i == from || (index & 1U) == 0) {  // one hash per pair
      h = hash32_once(index >> 1U, r.k0, r.k1);
    }
    row[i] = colour_value(row[i], i, h, r);
  }
}

// Everything a depth row needs besides its pixels.
struct DepthRow {
  float scale;               // 1 + scale bias
  float k_sd;                // σ_Z / Z² per unit of the table normal: k / kNormalSumSd
  std::uint32_t drop_below;  // dropout · 2^16
  std::uint32_t first;
  std::uint32_t k0;
  std::uint32_t k1;
};

// One depth pixel: the renderer's 0 (edge band, out of range) stays 0; elsewhere the true depth
// with its scale bias and σ_Z = k·Z², dropped when the hash's upper 16 bits fall below
// `drop_below`, kept within 100..10000 mm, rounded half up. The float operations in this order,
// with no contraction, in both paths.
inline std::uint16_t depth_value(std::uint16_t measured, float z_true, std::uint32_t h,
                                 const DepthRow& r) {
  const float kn = static_cast<float>(normal16(h & 0xFFFFU)) * r.k_sd;
  const float z = z_true * r.scale;
  const float zn = z + (z * z) * kn;
  const int mm = static_cast<int>(zn * 1000.0F + 0.5F);  // z < 20 m: no overflow
  const bool keep = (measured != 0) & ((h >> 16U) >= r.drop_below) & (mm >= 100) & (mm <= 10000);
  return static_cast<std::uint16_t>(keep ? mm : 0);
}

inline void depth_span(std::uint16_t* out, const float* z_true, int from, int to,
                       const DepthRow& r) {
  for (int i = from; i < to; ++i) {
    const std::uint32_t h = hash32_once(r.first + static_cast<std::uint32_t>(i), r.k0, r.k1);
    out[i] = depth_value(out[i], z_true[i], h, r);
  }
}

// The vector paths: each runs a row from `from` (colour: an even value index) in whole steps and
// returns where it stopped; the portable span finishes the row. Call one only where
// FastSensorNoise::best_path() allows it.
int colour_avx512(std::uint8_t* row, int from, int n, const ColourRow& r);
int depth_avx512(std::uint16_t* out, const float* z_true, int from, int n, const DepthRow& r);
int colour_avx2(std::uint8_t* row, int from, int n, const ColourRow& r,
                const std::int32_t* sigma32);
int depth_avx2(std::uint16_t* out, const float* z_true, int from, int n, const DepthRow& r);

}  // namespace labmm::drivers::sim::world::noise
