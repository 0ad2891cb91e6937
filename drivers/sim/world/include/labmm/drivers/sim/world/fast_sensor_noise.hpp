#pragma once
// The wrist camera's sensor models after the blur, in one pass over each image: the photometric
// gain, vignetting and bias (core/vision's apply_photometric: c·gain·(1 − v·r²) + bias, r the
// distance from the image centre over the half-diagonal), then the same noise models as
// core/vision's apply_photometric and apply_depth_model (colour: σ² = read² + shot_gain × signal
// per channel; depth: σ_Z = Z²·subpixel / (f·B), a scale bias, random dropout, the 0.1..10 m
// range), with a faster generator.
//
// The generator is counter-based: every value's random bits are a hash of (the frame's seed, the
// value's index in the image), so no value depends on the one before and the loops have no serial
// dependency. A normal deviate takes 16 random bits: the sum of four table values picked by its
// four nibbles, from a 16-point symmetric distribution chosen so that the sum has the normal's
// mean, variance and kurtosis (3.001) and its CDF within 0.0034 of Φ (cut at ±4.24σ). One round
// of a 32-bit hash gives two colour values, or one depth value and its 16 dropout bits.
//
// The colour pass is integer arithmetic: gain, vignetting and bias in 32-bit fixed point (within
// 0.001 DN of the model before rounding), the noise in 16-bit (σ by level from a 256-entry table,
// σ·n by vpmulhrsw); the depth pass is float (no FMA contraction). An AVX-512 (F+BW) path and an
// AVX2 path, picked at load time, and a portable path for any x86-64 do the same operations lane by
// lane, so all give the same bytes (tested). Deterministic for a given seed, whatever the pixels'
// order of evaluation.
#include <array>
#include <cstdint>
#include <vector>

#include "labmm/core/vision/render_scene.hpp"

namespace labmm::drivers::sim::world {

struct NoiseLevels {
  // Photometric (deterministic): applied before the noise, to the blurred 8-bit image.
  double gain = 1.0;
  double bias = 0.0;
  double vignetting = 0.0;
  // Colour noise.
  double read_noise_dn = 0.0;
  double shot_noise_gain = 0.0;
  // Depth (RealSense D435-like).
  bool depth_noise = false;
  double depth_subpixel = 0.08;
  double depth_focal_px = 424.0;
  double depth_baseline_m = 0.050;
  double depth_dropout = 0.0;
  double depth_scale_bias = 0.0;
};

class FastSensorNoise {
 public:
  explicit FastSensorNoise(const NoiseLevels& levels);

  // frame.colour (CV_8UC3, blurred): gain, vignetting, bias, rounded to 8 bits, then the colour
  // noise; frame.depth_mm is rebuilt from frame.depth_true_m with the depth noise where the
  // renderer measured a depth (its edge band and the out-of-range pixels stay 0).
  void apply(core::vision::RenderedFrame& frame, std::uint64_t seed);

  // The code paths, fastest first; every one gives the same bytes. A pass runs the fastest this
  // CPU has, or a slower one that a test or benchmark asks for (to compare the bytes or times).
  enum class Path { kAvx512, kAvx2, kPortable };
  static Path best_path();
  static bool path_available(Path p) {
    return static_cast<int>(p) >= static_cast<int>(best_path());
  }
  void set_path(Path p) { requested_ = p; }

  // The 16 values a nibble picks (their sum over four nibbles is the normal deviate, in units of
  // kNormalSumSd) and that sum's standard deviation, √(4·mean(t²)) = √2221.5.
  static const std::array<std::int8_t, 16>& normal_table();
  static constexpr double kNormalSumSd = 47.132791133137870;

 private:
  void build_vignette(int width, int height);

  NoiseLevels levels_;
  Path requested_ = Path::kAvx512;
  // Photometric factor gain·(1 − v·r²) in units of 2^-photometric_shift_: per row A − C[x], C
  // the column's part per colour value of a row.
  int photometric_shift_ = 0;
  std::vector<std::int32_t> column_c_;
  int vignette_w_ = 0;
  int vignette_h_ = 0;
  // σ(level) / kNormalSumSd in units of 2^-(8 + noise_shift_) DN.
  int noise_shift_ = 0;
  std::array<std::int16_t, 256> sigma_q_{};
  std::array<std::int32_t, 256> sigma_q32_{};  // the same, for the AVX2 path's gathers
};

}  // namespace labmm::drivers::sim::world
