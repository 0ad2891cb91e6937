#pragma once
// The wrist camera's sensor noise, the same models as core/vision's apply_photometric and
// apply_depth_model (colour: σ² = read² + shot_gain × signal per channel; depth: σ_Z =
// Z²·subpixel / (f·B), a scale bias, random dropout, the 0.1..10 m range) with a faster
// generator: normal deviates are read from a 4096-entry table of the standard normal's quantiles
// (12 bits of SplitMix64 each, five per draw) instead of Box–Muller's log and cos per value.
// The renderer's own models cost ~60 ms per 640×480 frame, this ~3 ms; the distributions differ
// only in the tails beyond ±3.4σ (the table's ends). Deterministic for a given seed.
#include <array>
#include <cstdint>

#include "labmm/core/vision/render_scene.hpp"

namespace labmm::drivers::sim::world {

struct NoiseLevels {
  double read_noise_dn = 0.0;
  double shot_noise_gain = 0.0;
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

  // Adds the noise to frame.colour (CV_8UC3, after gain/vignetting) and rebuilds frame.depth_mm
  // from frame.depth_true_m where the renderer measured a depth (its edge band stays invalid).
  void apply(core::vision::RenderedFrame& frame, std::uint64_t seed) const;

 private:
  NoiseLevels levels_;
  std::array<float, 256> colour_sigma_{};  // σ per 8-bit level
};

// The standard normal's quantiles at (i + 0.5) / 4096 (built once).
const std::array<float, 4096>& normal_quantiles();

}  // namespace labmm::drivers::sim::world
