#include "labmm/drivers/sim/world/fast_sensor_noise.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace labmm::drivers::sim::world {

namespace {

// SplitMix64's finaliser: derives the frame's two 32-bit keys from its 64-bit seed.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

// Two rounds of a 32-bit integer hash (xorshift-multiply, "lowbias32"'s constants) over the
// value's index, keyed before each round: 32-bit multiplies vectorise (vpmulld), 64-bit ones do
// not on AVX2. Keying twice, not once, keeps two frames' noise fields from being shifted copies
// of each other (with a single additive key, frame b = frame a shifted by some index).
inline std::uint32_t mix32(std::uint32_t x) {
  x ^= x >> 16U;
  x *= 0x7FEB352DU;
  x ^= x >> 15U;
  x *= 0x846CA68BU;
  x ^= x >> 16U;
  return x;
}

// The depth noise's hash: the two rounds, each keyed.
inline std::uint32_t hash32(std::uint32_t i, std::uint32_t k0, std::uint32_t k1) {
  return mix32(mix32(i ^ k0) ^ k1);
}

// One round of the same hash over an index keyed multiplicatively (k0 odd): the frame's inputs
// i·k0 + k1 are a different arithmetic progression for every frame, not a shifted copy of
// another frame's, so one round is enough for the colour noise (the depth keeps two rounds and
// its quantile table).
inline std::uint32_t hash32_once(std::uint32_t i, std::uint32_t k0, std::uint32_t k1) {
  return mix32(i * k0 + k1);
}

// A standard normal deviate from 32 random bits without a table: the sum of the word's eight
// nibbles (Irwin–Hall of eight uniforms on 0..15: mean 60, variance 8·(16² − 1)/12 = 170),
// centred and scaled to unit variance. Mean and variance are exact; the shape is the normal's
// to a kurtosis of 2.85 (3 for the normal), cut at ±4.6σ, in steps of 0.077σ (far below the
// 1 DN rounding that follows). Why not the quantile table: GCC emulates a table gather with
// eight scalar loads per vector, which cost most of the pass.
inline float nibble_normal(std::uint32_t h) {
  std::uint32_t x = (h & 0x0F0F0F0FU) + ((h >> 4U) & 0x0F0F0F0FU);  // four bytes ≤ 30
  x += x >> 16U;                                                    // two bytes ≤ 60
  x += x >> 8U;                                                     // one byte ≤ 120
  constexpr float kInvSd = 0.07669649888473704F;                    // 1 / √170
  return static_cast<float>(static_cast<int>(x & 0xFFU) - 60) * kInvSd;
}

// √a for a ≥ 0 in plain float operations (they vectorise; std::sqrt's errno path does not): the
// exponent-halving guess (within 4 %), then two Newton steps (0.08 %, then ~1 ulp). a below
// 10⁻³⁰ (no noise at all) is taken as 10⁻³⁰: σ ~ 10⁻¹⁵ DN.
inline float sqrt_positive(float a) {
  const std::int32_t bits = std::max(std::bit_cast<std::int32_t>(a), 0x0DA24260);  // 1e-30f
  const float x = std::bit_cast<float>(bits);
  float y = std::bit_cast<float>((bits >> 1) + 0x1FBD1DF5);
  y = 0.5F * (y + x / y);
  y = 0.5F * (y + x / y);
  return y;
}

// One row of colour values (3 per pixel): photometric then noise. `r2_row` is the row's
// (y − cy)² / r²max, `first` the row's first value's index in the image. σ = √(read² + shot·level)
// per value (a vector square root, correctly rounded in every clone: no table gather either; its
// square root is sqrt_positive's, as std::sqrt with errno keeps GCC from vectorising).
__attribute__((target_clones("avx2", "default"))) void colour_row(
    std::uint8_t* __restrict row, int n, const float* __restrict column_r2, float r2_row,
    float gain, float vignetting, float bias, float read2, float shot, std::uint32_t first,
    std::uint32_t k0, std::uint32_t k1) {
  for (int i = 0; i < n; ++i) {
    const float factor = gain * (1.0F - vignetting * (column_r2[i] + r2_row));
    const float s = static_cast<float>(row[i]) * factor + bias;
    // Rounded to 8 bits (the camera's image before its noise), half up; clamped as integers
    // (float compare-selects keep GCC from vectorising; |s| < 2^31 by far, so the conversion is
    // exact where it matters).
    const int level = std::clamp(static_cast<int>(s + 0.5F), 0, 255);
    const float l = static_cast<float>(level);
    const float sigma = sqrt_positive(read2 + shot * l);
    const float v =
        l + sigma * nibble_normal(hash32_once(first + static_cast<std::uint32_t>(i), k0, k1));
    row[i] = static_cast<std::uint8_t>(std::clamp(static_cast<int>(v + 0.5F), 0, 255));
  }
}

// One row of depth: the renderer's 0 (edge band, out of range) stays 0; elsewhere the true depth
// with its scale bias and σ_Z = k·Z² (k = 0: no noise), dropped when 20 further bits of the hash
// fall below `drop_below` (dropout · 2^20), kept within 100..10000 mm, rounded half up.
__attribute__((target_clones("avx2", "default"))) void depth_row(
    std::uint16_t* __restrict out, const float* __restrict z_true, int n, float scale, float k,
    std::uint32_t drop_below, const float* __restrict quantiles, std::uint32_t first,
    std::uint32_t k0, std::uint32_t k1) {
  for (int i = 0; i < n; ++i) {
    const std::uint32_t h = hash32(first + static_cast<std::uint32_t>(i), k0, k1);
    float z = z_true[i] * scale;
    z = z + z * z * k * quantiles[h & 0xFFFU];
    const int mm = static_cast<int>(z * 1000.0F + 0.5F);  // z < 20 m: no overflow
    // & not &&: no branches in the loop (it vectorises).
    const bool keep = (out[i] != 0) & ((h >> 12U) >= drop_below) & (mm >= 100) & (mm <= 10000);
    out[i] = static_cast<std::uint16_t>(keep ? mm : 0);
  }
}

}  // namespace

const std::array<float, 4096>& normal_quantiles() {
  static const std::array<float, 4096> kTable = [] {
    std::array<float, 4096> t{};
    for (std::size_t i = 0; i < t.size(); ++i) {
      // Φ(x) = p by bisection on erfc (monotone); 60 halvings reach double precision.
      const double p = (static_cast<double>(i) + 0.5) / 4096.0;
      double lo = -10.0;
      double hi = 10.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        const double cdf = 0.5 * std::erfc(-mid / std::sqrt(2.0));
        (cdf < p ? lo : hi) = mid;
      }
      t[i] = static_cast<float>(0.5 * (lo + hi));
    }
    return t;
  }();
  return kTable;
}

FastSensorNoise::FastSensorNoise(const NoiseLevels& levels) : levels_(levels) {
  (void)normal_quantiles();
}

void FastSensorNoise::build_vignette(int width, int height) {
  // As the renderer's vignetting: r² from the image centre over the half-diagonal's square.
  const double cx = (width - 1) * 0.5;
  const double cy = (height - 1) * 0.5;
  const double r2max = cx * cx + cy * cy;
  column_r2_.resize(static_cast<std::size_t>(width) * 3);
  for (int x = 0; x < width; ++x) {
    const auto f = static_cast<float>((x - cx) * (x - cx) / r2max);
    for (int c = 0; c < 3; ++c) {
      column_r2_[static_cast<std::size_t>(x) * 3 + static_cast<std::size_t>(c)] = f;
    }
  }
  vignette_w_ = width;
  vignette_h_ = height;
}

void FastSensorNoise::apply(core::vision::RenderedFrame& frame, std::uint64_t seed) {
  const std::uint64_t kc = mix64(seed);
  const std::uint64_t kd = mix64(seed ^ 0xA5A5A5A5ULL);
  const float* q = normal_quantiles().data();
  const int w = frame.colour.cols;
  const int h = frame.colour.rows;
  if (vignette_w_ != w || vignette_h_ != h) {
    build_vignette(w, h);
  }
  const double cy = (h - 1) * 0.5;
  const double r2max = (w - 1) * 0.5 * (w - 1) * 0.5 + cy * cy;
  const auto read2 = static_cast<float>(levels_.read_noise_dn * levels_.read_noise_dn);
  const auto shot = static_cast<float>(levels_.shot_noise_gain);
  for (int y = 0; y < h; ++y) {
    const auto r2_row = static_cast<float>((y - cy) * (y - cy) / r2max);
    colour_row(frame.colour.ptr<std::uint8_t>(y), w * 3, column_r2_.data(), r2_row,
               static_cast<float>(levels_.gain), static_cast<float>(levels_.vignetting),
               static_cast<float>(levels_.bias), read2, shot,
               static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(w * 3),
               static_cast<std::uint32_t>(kc) | 1U, static_cast<std::uint32_t>(kc >> 32U));
  }
  if (!levels_.depth_noise && levels_.depth_dropout <= 0.0) {
    return;
  }
  const auto k = static_cast<float>(levels_.depth_noise
                                        ? levels_.depth_subpixel /
                                              (levels_.depth_focal_px * levels_.depth_baseline_m)
                                        : 0.0);
  const auto drop_below = static_cast<std::uint32_t>(
      std::ceil(std::clamp(levels_.depth_dropout, 0.0, 1.0) * 1048576.0));
  const auto scale = static_cast<float>(levels_.depth_noise ? 1.0 + levels_.depth_scale_bias : 1.0);
  const int dw = frame.depth_mm.cols;
  for (int y = 0; y < frame.depth_mm.rows; ++y) {
    depth_row(frame.depth_mm.ptr<std::uint16_t>(y), frame.depth_true_m.ptr<float>(y), dw, scale, k,
              drop_below, q, static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(dw),
              static_cast<std::uint32_t>(kd), static_cast<std::uint32_t>(kd >> 32U));
  }
}

}  // namespace labmm::drivers::sim::world
