#include "labmm/drivers/sim/world/fast_sensor_noise.hpp"

#include <algorithm>
#include <cmath>

namespace labmm::drivers::sim::world {

namespace {

class Bits {
 public:
  explicit Bits(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  // A standard normal deviate from 12 bits (five per 64-bit draw).
  float normal() {
    if (left_ == 0) {
      word_ = next();
      left_ = 5;
    }
    const auto i = static_cast<std::size_t>(word_ & 0xFFFU);
    word_ >>= 12U;
    --left_;
    return normal_quantiles()[i];
  }
  // Uniform in [0, 1) from 24 bits.
  double uniform() { return static_cast<double>(next() >> 40U) * 0x1.0p-24; }

 private:
  std::uint64_t state_;
  std::uint64_t word_ = 0;
  int left_ = 0;
};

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
  for (std::size_t v = 0; v < colour_sigma_.size(); ++v) {
    colour_sigma_[v] =
        static_cast<float>(std::sqrt(levels.read_noise_dn * levels.read_noise_dn +
                                     levels.shot_noise_gain * static_cast<double>(v)));
  }
  (void)normal_quantiles();
}

void FastSensorNoise::apply(core::vision::RenderedFrame& frame, std::uint64_t seed) const {
  Bits rng(seed);
  if (levels_.read_noise_dn > 0.0 || levels_.shot_noise_gain > 0.0) {
    for (int y = 0; y < frame.colour.rows; ++y) {
      auto* row = frame.colour.ptr<std::uint8_t>(y);
      const int n = frame.colour.cols * 3;
      for (int i = 0; i < n; ++i) {
        const float v = static_cast<float>(row[i]) + colour_sigma_[row[i]] * rng.normal();
        // Round half up after clamping (no libm call in the hot loop).
        row[i] = static_cast<std::uint8_t>(std::clamp(v, 0.0F, 255.0F) + 0.5F);
      }
    }
  }
  if (!levels_.depth_noise && levels_.depth_dropout <= 0.0) {
    return;
  }
  Bits drng(seed ^ 0xA5A5A5A5ULL);
  const double k = levels_.depth_subpixel / (levels_.depth_focal_px * levels_.depth_baseline_m);
  for (int y = 0; y < frame.depth_mm.rows; ++y) {
    const auto* zr = frame.depth_true_m.ptr<float>(y);
    auto* out = frame.depth_mm.ptr<std::uint16_t>(y);
    for (int x = 0; x < frame.depth_mm.cols; ++x) {
      if (out[x] == 0) {
        continue;  // the renderer's invalid band or out of range
      }
      double z = zr[x];
      if (levels_.depth_noise) {
        z *= 1.0 + levels_.depth_scale_bias;
        z += z * z * k * static_cast<double>(drng.normal());
      }
      const bool dropped = levels_.depth_dropout > 0.0 && drng.uniform() < levels_.depth_dropout;
      out[x] = (dropped || !(z > 0.1) || z > 10.0) ? std::uint16_t{0}
                                                   : static_cast<std::uint16_t>(z * 1000.0 + 0.5);
    }
  }
}

}  // namespace labmm::drivers::sim::world
