// FastSensorNoise's statistics against its models on flat frames: colour mean and σ² = read² +
// shot_gain·signal, no correlation between neighbouring values; depth σ_Z = Z²·subpixel/(f·B),
// the scale bias, the dropout fraction, the renderer's invalid pixels kept invalid; the gain,
// vignetting and bias folded into the same pass; the same seed gives the same bytes and another
// seed other bytes.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "labmm/drivers/sim/world/fast_sensor_noise.hpp"
#include "labmm/test/test_options.hpp"
#include "sim_test_views.hpp"

namespace sw = labmm::drivers::sim::world;
namespace v = labmm::core::vision;

namespace {

using labmm::test::sim::flat_frame;

sw::NoiseLevels model() {
  sw::NoiseLevels n;
  n.read_noise_dn = 2.0;
  n.shot_noise_gain = 0.05;
  n.depth_noise = true;
  n.depth_dropout = 0.02;
  n.depth_scale_bias = 0.01;
  return n;
}

}  // namespace

TEST(FastSensorNoise, ColourNoiseHasTheModelsMeanAndSigmaAndNoCorrelation) {
  const sw::NoiseLevels n = model();
  sw::FastSensorNoise noise(n);
  const std::uint64_t cases = labmm::test::case_count(3);
  for (std::uint64_t c = 0; c < cases; ++c) {
    const int level = 40 + static_cast<int>(c % 5) * 40;  // 40, 80, ... 200
    v::RenderedFrame f = flat_frame(level, 1.5);
    noise.apply(f, labmm::test::seed() + c);
    const cv::Mat values = f.colour.reshape(1, 1);
    double sum = 0.0;
    double sum2 = 0.0;
    double lag = 0.0;  // Σ (x_i − μ)(x_{i+1} − μ), along the row-major order (channels, pixels)
    const auto* p = values.ptr<std::uint8_t>(0);
    const int count = values.cols;
    for (int i = 0; i < count; ++i) {
      sum += p[i];
      sum2 += static_cast<double>(p[i]) * p[i];
    }
    const double mean = sum / count;
    const double var = sum2 / count - mean * mean;
    for (int i = 0; i + 1 < count; ++i) {
      lag += (p[i] - mean) * (p[i + 1] - mean);
    }
    const double rho = lag / (count - 1) / var;
    // Rounding to integers adds 1/12 DN² to the model's variance.
    const double want =
        std::sqrt(n.read_noise_dn * n.read_noise_dn + n.shot_noise_gain * level + 1.0 / 12.0);
    std::printf("level %d: mean %.3f, sigma %.3f (model %.3f), lag-1 correlation %.4f\n", level,
                mean, std::sqrt(var), want, rho);
    EXPECT_NEAR(mean, level, 0.03);
    EXPECT_NEAR(std::sqrt(var), want, 0.02 * want);
    EXPECT_LT(std::abs(rho), 0.01);
  }
}

TEST(FastSensorNoise, DepthNoiseFollowsTheRealSenseModel) {
  const sw::NoiseLevels n = model();
  sw::FastSensorNoise noise(n);
  for (const double z : {0.4, 1.5}) {
    v::RenderedFrame f = flat_frame(100, z);
    // A band the renderer left invalid, and pixels beyond the 10 m range.
    f.depth_mm.row(10).setTo(0);
    f.depth_true_m.row(20).setTo(12.0);
    noise.apply(f, labmm::test::seed());
    EXPECT_EQ(cv::countNonZero(f.depth_mm.row(10)), 0);
    EXPECT_EQ(cv::countNonZero(f.depth_mm.row(20)), 0);
    double sum = 0.0;
    double sum2 = 0.0;
    std::int64_t valid = 0;
    std::int64_t total = 0;
    for (int y = 0; y < f.depth_mm.rows; ++y) {
      if (y == 10 || y == 20) {
        continue;
      }
      for (int x = 0; x < f.depth_mm.cols; ++x) {
        const std::uint16_t d = f.depth_mm.at<std::uint16_t>(y, x);
        ++total;
        if (d != 0) {
          ++valid;
          sum += d;
          sum2 += static_cast<double>(d) * d;
        }
      }
    }
    const double mean = sum / valid;
    const double sigma = std::sqrt(sum2 / valid - mean * mean);
    const double zb = z * (1.0 + n.depth_scale_bias);
    const double want_mm = std::sqrt(
        std::pow(1e3 * zb * zb * n.depth_subpixel / (n.depth_focal_px * n.depth_baseline_m), 2) +
        1.0 / 12.0);
    const double dropped = 1.0 - static_cast<double>(valid) / total;
    std::printf("Z %.1f m: mean %.2f mm (model %.2f), sigma %.3f mm (model %.3f), dropout %.4f\n",
                z, mean, 1e3 * zb, sigma, want_mm, dropped);
    EXPECT_NEAR(mean, 1e3 * zb, 0.1);
    EXPECT_NEAR(sigma, want_mm, 0.03 * want_mm);
    EXPECT_NEAR(dropped, n.depth_dropout, 0.002);
  }
}

TEST(FastSensorNoise, GainVignettingAndBiasRunInTheSamePass) {
  sw::NoiseLevels n;  // no noise: the photometric part alone
  n.gain = 1.2;
  n.bias = 5.0;
  n.vignetting = 0.15;
  sw::FastSensorNoise noise(n);
  v::RenderedFrame f = flat_frame(100, 1.0);
  noise.apply(f, 1);
  const double cx = 639 * 0.5;
  const double cy = 479 * 0.5;
  for (const auto& [x, y] : {std::pair{0, 0}, {320, 240}, {639, 479}, {100, 400}}) {
    const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (cx * cx + cy * cy);
    const double want = 100.0 * 1.2 * (1.0 - 0.15 * r2) + 5.0;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(f.colour.at<cv::Vec3b>(y, x)[k], want, 0.5 + 1e-6) << x << "," << y;
    }
  }
  // Saturation: a bright flat frame clips at 255, not wraps.
  v::RenderedFrame bright = flat_frame(250, 1.0);
  noise.apply(bright, 1);
  EXPECT_EQ(bright.colour.at<cv::Vec3b>(240, 320)[0], 255);
}

TEST(FastSensorNoise, TheSameSeedGivesTheSameBytesAndAnotherSeedOthers) {
  sw::FastSensorNoise noise(model());
  v::RenderedFrame a = flat_frame(120, 1.0);
  v::RenderedFrame b = flat_frame(120, 1.0);
  v::RenderedFrame c = flat_frame(120, 1.0);
  noise.apply(a, 42);
  noise.apply(b, 42);
  noise.apply(c, 43);
  EXPECT_EQ(cv::norm(a.colour, b.colour, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth_mm, b.depth_mm, cv::NORM_INF), 0.0);
  // Another seed: about as many values differ as the noise allows (σ ≈ 3.3 DN: ~88 %).
  const double differ =
      static_cast<double>(cv::countNonZero(a.colour.reshape(1) != c.colour.reshape(1))) /
      (a.colour.total() * 3);
  EXPECT_GT(differ, 0.8);
  // And the two frames' noise is uncorrelated.
  cv::Mat fa;
  cv::Mat fc;
  a.colour.reshape(1).convertTo(fa, CV_64F, 1.0, -120.0);
  c.colour.reshape(1).convertTo(fc, CV_64F, 1.0, -120.0);
  const double rho = fa.dot(fc) / std::sqrt(fa.dot(fa) * fc.dot(fc));
  EXPECT_LT(std::abs(rho), 0.01);
}
