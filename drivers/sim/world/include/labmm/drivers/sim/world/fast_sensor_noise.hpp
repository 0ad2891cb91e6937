#pragma once
// The wrist camera's sensor models after the blur, in one pass over each image: the photometric
// gain, vignetting and bias (core/vision's apply_photometric: c·gain·(1 − v·r²) + bias, r the
// distance from the image centre over the half-diagonal), then the same noise models as
// core/vision's apply_photometric and apply_depth_model (colour: σ² = read² + shot_gain × signal
// per channel; depth: σ_Z = Z²·subpixel / (f·B), a scale bias, random dropout, the 0.1..10 m
// range), with a faster generator.
//
// The generator is counter-based: every value's random bits are a hash of (the frame's seed, the
// value's index in the image), so no value depends on the one before, the loops have no serial
// dependency and vectorise (built for AVX2 and for plain x86-64, picked at load time; both give
// the same bytes: no FMA contraction, the same float operations lane by lane). Colour: one round
// of a 32-bit hash per value, keyed multiplicatively, whose eight nibbles sum to a normal deviate
// (Irwin–Hall of 8: exact mean and variance, kurtosis 2.85, cut at ±4.6σ; no table, so no
// gathers). Depth: two rounds; a normal deviate from a 4096-entry table of the standard normal's
// quantiles (12 bits; it differs from the normal only beyond ±3.4σ) and 20 bits for the dropout.
// Deterministic for a given seed, whatever the pixels' order of evaluation.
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

 private:
  void build_vignette(int width, int height);

  NoiseLevels levels_;
  std::vector<float> column_r2_;  // (x − cx)² / r²max per colour value of a row
  int vignette_w_ = 0;
  int vignette_h_ = 0;
};

// The standard normal's quantiles at (i + 0.5) / 4096 (built once).
const std::array<float, 4096>& normal_quantiles();

}  // namespace labmm::drivers::sim::world
