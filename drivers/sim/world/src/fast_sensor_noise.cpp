#include "labmm/drivers/sim/world/fast_sensor_noise.hpp"

#include <algorithm>
#include <cmath>

#include "sensor_noise_kernels.hpp"

namespace labmm::drivers::sim::world {

namespace {

// SplitMix64's finaliser: derives the frame's two 32-bit keys from its 64-bit seed.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

}  // namespace

FastSensorNoise::Path FastSensorNoise::best_path() {
  static const Path kBest = [] {
    if (__builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx512bw") != 0) {
      return Path::kAvx512;
    }
    return __builtin_cpu_supports("avx2") != 0 ? Path::kAvx2 : Path::kPortable;
  }();
  return kBest;
}

const std::array<std::int8_t, 16>& FastSensorNoise::normal_table() {
  return noise::kNormalTable;
}

FastSensorNoise::FastSensorNoise(const NoiseLevels& levels) : levels_(levels) {
  // The photometric shift: the largest (≤ 20: 2^-20 of the factor, 0.0003 DN at 255) that keeps
  // 255 · factor + bias + the rounding, and the factor's row and column parts, within int32
  // (ps = 20 up to gain ~7; the scenario allows 5).
  const double g = levels_.gain;
  const double v = levels_.vignetting;
  const double fmax = std::max({std::abs(g), std::abs(g * (1.0 - v)), std::abs(g * v)});
  photometric_shift_ = 20;
  while (photometric_shift_ > 1 &&
         (255.0 * fmax + std::abs(levels_.bias) + 2.0) * std::ldexp(1.0, photometric_shift_) +
                 512.0 >
             2147483647.0) {
    --photometric_shift_;
  }
  // σ by level in fixed point: the noise shift is the largest (≤ 12) that keeps the largest σ
  // within int16 (σ up to ~6000 DN; the scenario allows ~71).
  std::array<double, 256> sigma{};
  double sigma_max = 0.0;
  for (std::size_t l = 0; l < sigma.size(); ++l) {
    const double var = levels_.read_noise_dn * levels_.read_noise_dn +
                       levels_.shot_noise_gain * static_cast<double>(l);
    sigma[l] = std::sqrt(std::max(var, 0.0)) / kNormalSumSd;
    sigma_max = std::max(sigma_max, sigma[l]);
  }
  noise_shift_ = 12;
  while (noise_shift_ > 0 && sigma_max * std::ldexp(1.0, 8 + noise_shift_) > 32767.0) {
    --noise_shift_;
  }
  for (std::size_t l = 0; l < sigma.size(); ++l) {
    sigma_q_[l] = static_cast<std::int16_t>(
        std::min(std::lround(sigma[l] * std::ldexp(1.0, 8 + noise_shift_)), 32767L));
    sigma_q32_[l] = sigma_q_[l];
  }
}

void FastSensorNoise::build_vignette(int width, int height) {
  // As the renderer's vignetting: r² from the image centre over the half-diagonal's square; the
  // column's part of the factor, gain·v·(x − cx)²/r²max, per colour value of a row.
  const double cx = (width - 1) * 0.5;
  const double cy = (height - 1) * 0.5;
  const double r2max = cx * cx + cy * cy;
  const double unit = std::ldexp(1.0, photometric_shift_);
  column_c_.resize(static_cast<std::size_t>(width) * 3);
  for (int x = 0; x < width; ++x) {
    const double r2 = (x - cx) * (x - cx) / r2max;
    const auto c =
        static_cast<std::int32_t>(std::lround(levels_.gain * levels_.vignetting * r2 * unit));
    for (int k = 0; k < 3; ++k) {
      column_c_[static_cast<std::size_t>(x) * 3 + static_cast<std::size_t>(k)] = c;
    }
  }
  vignette_w_ = width;
  vignette_h_ = height;
}

void FastSensorNoise::apply(core::vision::RenderedFrame& frame, std::uint64_t seed) {
  const std::uint64_t kc = mix64(seed);
  const std::uint64_t kd = mix64(seed ^ 0xA5A5A5A5ULL);
  // The requested path, or the fastest this CPU has if that is slower.
  const Path path =
      static_cast<int>(requested_) >= static_cast<int>(best_path()) ? requested_ : best_path();
  const int w = frame.colour.cols;
  const int h = frame.colour.rows;
  if (vignette_w_ != w || vignette_h_ != h) {
    build_vignette(w, h);
  }
  const double cy = (h - 1) * 0.5;
  const double r2max = (w - 1) * 0.5 * (w - 1) * 0.5 + cy * cy;
  const double unit = std::ldexp(1.0, photometric_shift_);
  noise::ColourRow r{};
  r.column_c = column_c_.data();
  r.ps = photometric_shift_;
  r.bias_q = static_cast<std::int32_t>(std::lround(levels_.bias * unit) +
                                       (1L << (photometric_shift_ - 1)));
  r.sigma_q = sigma_q_.data();
  r.g = noise_shift_;
  r.k0 = static_cast<std::uint32_t>(kc) | 1U;
  r.k1 = static_cast<std::uint32_t>(kc >> 32U);
  const int n = w * 3;
  for (int y = 0; y < h; ++y) {
    const double r2_row = (y - cy) * (y - cy) / r2max;
    r.a_row = static_cast<std::int32_t>(
        std::lround(levels_.gain * (1.0 - levels_.vignetting * r2_row) * unit));
    r.first = static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(n);
    std::uint8_t* row = frame.colour.ptr<std::uint8_t>(y);
    int i = 0;
    if (path != Path::kPortable) {
      // The vector paths start at an even value index (a pair's first value).
      i = std::min(static_cast<int>(r.first & 1U), n);
      noise::colour_span(row, 0, i, r);
      i = path == Path::kAvx512 ? noise::colour_avx512(row, i, n, r)
                                : noise::colour_avx2(row, i, n, r, sigma_q32_.data());
    }
    noise::colour_span(row, i, n, r);
  }
  if (!levels_.depth_noise && levels_.depth_dropout <= 0.0) {
    return;
  }
  const double k = levels_.depth_noise ? levels_.depth_subpixel /
                                             (levels_.depth_focal_px * levels_.depth_baseline_m)
                                       : 0.0;
  noise::DepthRow d{};
  d.k_sd = static_cast<float>(k / kNormalSumSd);
  d.drop_below =
      static_cast<std::uint32_t>(std::ceil(std::clamp(levels_.depth_dropout, 0.0, 1.0) * 65536.0));
  d.scale = static_cast<float>(levels_.depth_noise ? 1.0 + levels_.depth_scale_bias : 1.0);
  d.k0 = static_cast<std::uint32_t>(kd) | 1U;
  d.k1 = static_cast<std::uint32_t>(kd >> 32U);
  const int dw = frame.depth_mm.cols;
  for (int y = 0; y < frame.depth_mm.rows; ++y) {
    d.first = static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(dw);
    std::uint16_t* out = frame.depth_mm.ptr<std::uint16_t>(y);
    const float* z_true = frame.depth_true_m.ptr<float>(y);
    const int i = path == Path::kAvx512 ? noise::depth_avx512(out, z_true, 0, dw, d)
                  : path == Path::kAvx2 ? noise::depth_avx2(out, z_true, 0, dw, d)
                                        : 0;
    noise::depth_span(out, z_true, i, dw, d);
  }
}

}  // namespace labmm::drivers::sim::world
