// FastSensorNoise beyond its models' first two moments: the AVX-512 and AVX2 paths give the
// portable path's (a plain x86-64's) bytes on random frames, sizes and levels; the colour and depth
// deviates are normal in shape (kurtosis, tails, CDF), which a sum of uniform nibbles or the
// earlier Irwin–Hall of eight would fail; the two colour values that share one hash (its two
// 16-bit halves) and values further apart are uncorrelated.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "labmm/drivers/sim/world/fast_sensor_noise.hpp"
#include "labmm/test/test_options.hpp"
#include "sim_test_views.hpp"

namespace sw = labmm::drivers::sim::world;
namespace v = labmm::core::vision;

namespace {

using labmm::test::sim::flat_frame;

double phi(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

// Shape of integer deviates d (σ_model before the 1 DN rounding): kurtosis, the fractions beyond
// 2σ and 3σ, and the CDF's largest distance from the normal's at the half-integers.
struct Shape {
  double sigma = 0.0;
  double kurtosis = 0.0;
  double beyond2 = 0.0;
  double beyond3 = 0.0;
  double cdf_error = 0.0;
};

Shape shape_of(const std::vector<int>& d, double sigma_model) {
  Shape s;
  double m2 = 0.0;
  double m4 = 0.0;
  for (const int x : d) {
    m2 += static_cast<double>(x) * x;
    m4 += static_cast<double>(x) * x * x * x;
  }
  const auto n = static_cast<double>(d.size());
  m2 /= n;
  m4 /= n;
  s.sigma = std::sqrt(m2);
  s.kurtosis = m4 / (m2 * m2);
  // Rounding to integers adds 1/12 to the variance; thresholds at half-integers.
  const double se = std::sqrt(sigma_model * sigma_model + 1.0 / 12.0);
  const int t2 = static_cast<int>(std::floor(2.0 * sigma_model));
  const int t3 = static_cast<int>(std::floor(3.0 * sigma_model));
  int lo = 0;
  int hi = 0;
  for (const int x : d) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    s.beyond2 += std::abs(x) > t2 ? 1.0 : 0.0;
    s.beyond3 += std::abs(x) > t3 ? 1.0 : 0.0;
  }
  s.beyond2 /= n;
  s.beyond3 /= n;
  std::vector<double> count(static_cast<std::size_t>(hi - lo + 1), 0.0);
  for (const int x : d) {
    count[static_cast<std::size_t>(x - lo)] += 1.0;
  }
  double cum = 0.0;
  for (int x = lo; x <= hi; ++x) {
    cum += count[static_cast<std::size_t>(x - lo)] / n;
    s.cdf_error = std::max(s.cdf_error, std::abs(cum - phi((x + 0.5) / se)));
  }
  return s;
}

void expect_normal(const Shape& s, double sigma_model, const char* what) {
  const double se = std::sqrt(sigma_model * sigma_model + 1.0 / 12.0);
  const double want2 = 2.0 * (1.0 - phi((std::floor(2.0 * sigma_model) + 0.5) / se));
  const double want3 = 2.0 * (1.0 - phi((std::floor(3.0 * sigma_model) + 0.5) / se));
  std::printf(
      "%s: sigma %.3f (model %.3f), kurtosis %.4f, beyond 2 sigma %.5f (normal %.5f), "
      "beyond 3 sigma %.5f (normal %.5f), CDF error %.4f\n",
      what, s.sigma, se, s.kurtosis, s.beyond2, want2, s.beyond3, want3, s.cdf_error);
  EXPECT_NEAR(s.sigma, se, 0.01 * se) << what;
  // Standard errors at ~300k samples: kurtosis 0.009, beyond 2σ 0.0004, beyond 3σ 0.0001.
  // Uniform nibbles summed (kurtosis 2.7) or eight of them (2.85) fail the first bound.
  EXPECT_NEAR(s.kurtosis, 3.0, 0.05) << what;
  EXPECT_NEAR(s.beyond2, want2, 0.003) << what;
  EXPECT_NEAR(s.beyond3, want3, 0.0008) << what;
  // The CDF's distance from Φ, exactly computed for this generator: 0.0052 at σ 20 DN, 0.0037 at
  // 8.5 (sampling adds up to ~0.001); the Irwin–Hall sums give 0.024 (four) and 0.015 (eight).
  EXPECT_LT(s.cdf_error, 0.0075) << what;
}

}  // namespace

TEST(FastSensorNoisePaths, TheTableNormalHasUnitVarianceAndZeroMean) {
  const auto& t = sw::FastSensorNoise::normal_table();
  double sum = 0.0;
  double sum2 = 0.0;
  for (const std::int8_t x : t) {
    sum += x;
    sum2 += static_cast<double>(x) * x;
    EXPECT_LE(std::abs(x), 63);  // two sums of two stay within a signed byte
  }
  EXPECT_EQ(sum, 0.0);
  EXPECT_NEAR(std::sqrt(4.0 * sum2 / 16.0), sw::FastSensorNoise::kNormalSumSd, 1e-12);
}

TEST(FastSensorNoisePaths, VectorAndPortablePathsGiveTheSameBytes) {
  using Path = sw::FastSensorNoise::Path;
  if (sw::FastSensorNoise::best_path() == Path::kPortable) {
    GTEST_SKIP() << "neither AVX-512 nor AVX2 on this CPU: only the portable path runs";
  }
  std::mt19937_64 rng(labmm::test::seed());
  const std::uint64_t cases = labmm::test::case_count(12);
  for (std::uint64_t c = 0; c < cases; ++c) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // The camera's frame first, then odd sizes (rows that start at odd value indices, tails).
    const int w = c == 0 ? 640 : 1 + static_cast<int>(rng() % 700);
    const int h = c == 0 ? 480 : 1 + static_cast<int>(rng() % 40);
    sw::NoiseLevels n;
    n.gain = 0.1 + 4.9 * u(rng);
    n.bias = -128.0 + 256.0 * u(rng);
    n.vignetting = u(rng);
    n.read_noise_dn = c % 3 == 0 ? 0.0 : 50.0 * u(rng) * u(rng);
    n.shot_noise_gain = c % 4 == 0 ? 0.0 : 10.0 * u(rng) * u(rng);
    n.depth_noise = c % 5 != 1;
    n.depth_dropout = c % 2 == 0 ? 0.0 : u(rng);
    n.depth_scale_bias = -0.1 + 0.2 * u(rng);
    v::RenderedFrame f;
    f.colour.create(h, w, CV_8UC3);
    cv::randu(f.colour, 0, 256);
    f.depth_true_m.create(h, w, CV_32FC1);
    cv::randu(f.depth_true_m, 0.0, 12.0);
    f.depth_mm.create(h, w, CV_16UC1);
    cv::randu(f.depth_mm, 0, 3);  // a third of the pixels invalid (0)
    const std::uint64_t seed = rng();
    v::RenderedFrame want;
    f.colour.copyTo(want.colour);
    f.depth_mm.copyTo(want.depth_mm);
    want.depth_true_m = f.depth_true_m;
    sw::FastSensorNoise portable(n);
    portable.set_path(Path::kPortable);
    portable.apply(want, seed);
    for (const Path p : {Path::kAvx512, Path::kAvx2}) {
      if (!sw::FastSensorNoise::path_available(p)) {
        continue;
      }
      v::RenderedFrame got;
      f.colour.copyTo(got.colour);
      f.depth_mm.copyTo(got.depth_mm);
      got.depth_true_m = f.depth_true_m;
      sw::FastSensorNoise vector(n);
      vector.set_path(p);
      vector.apply(got, seed);
      const char* name = p == Path::kAvx512 ? "AVX-512" : "AVX2";
      EXPECT_EQ(cv::norm(got.colour, want.colour, cv::NORM_INF), 0.0)
          << name << ", case " << c << " " << w << "x" << h;
      EXPECT_EQ(cv::norm(got.depth_mm, want.depth_mm, cv::NORM_INF), 0.0)
          << name << ", case " << c << " " << w << "x" << h;
    }
    // And the pass changed something (the comparison is not of two untouched frames).
    EXPECT_GT(cv::norm(want.colour, f.colour, cv::NORM_INF), 0.0) << "case " << c;
  }
}

TEST(FastSensorNoisePaths, ColourDeviatesAreNormal) {
  // σ = 20 DN at level 128: the 1 DN rounding and the 0/255 clip (±6σ) barely touch the shape.
  sw::NoiseLevels n;
  n.read_noise_dn = 20.0;
  sw::FastSensorNoise noise(n);
  v::RenderedFrame f = flat_frame(128, 1.0);
  noise.apply(f, labmm::test::seed());
  const cv::Mat values = f.colour.reshape(1, 1);
  std::vector<int> d(values.total());
  for (std::size_t i = 0; i < d.size(); ++i) {
    d[i] = values.at<std::uint8_t>(0, static_cast<int>(i)) - 128;
  }
  expect_normal(shape_of(d, 20.0), 20.0, "colour");
}

TEST(FastSensorNoisePaths, DepthDeviatesAreNormal) {
  sw::NoiseLevels n;
  n.depth_noise = true;  // σ_Z at 1.5 m: 8.49 mm
  sw::FastSensorNoise noise(n);
  v::RenderedFrame f = flat_frame(100, 1.5);
  noise.apply(f, labmm::test::seed());
  std::vector<int> d;
  d.reserve(f.depth_mm.total());
  for (int y = 0; y < f.depth_mm.rows; ++y) {
    for (int x = 0; x < f.depth_mm.cols; ++x) {
      d.push_back(f.depth_mm.at<std::uint16_t>(y, x) - 1500);
    }
  }
  const double sigma = 1.5 * 1.5 * 1e3 * n.depth_subpixel / (n.depth_focal_px * n.depth_baseline_m);
  expect_normal(shape_of(d, sigma), sigma, "depth");
}

TEST(FastSensorNoisePaths, ValuesSharingAHashAndFurtherApartAreUncorrelated) {
  sw::NoiseLevels n;
  n.read_noise_dn = 10.0;
  sw::FastSensorNoise noise(n);
  const std::uint64_t cases = labmm::test::case_count(2);
  for (std::uint64_t c = 0; c < cases; ++c) {
    v::RenderedFrame f = flat_frame(128, 1.0);
    noise.apply(f, labmm::test::seed() + c);
    const cv::Mat values = f.colour.reshape(1, 1);
    const auto* p = values.ptr<std::uint8_t>(0);
    const int count = values.cols;
    // Lags: the pair's two halves (even i, i + 1 only), the next pixel's channel, the next row.
    for (const int lag : {1, 2, 3, 6, 640 * 3}) {
      const int stride = lag == 1 ? 2 : 1;
      double sxy = 0.0;
      double sxx = 0.0;
      double syy = 0.0;
      for (int i = 0; i + lag < count; i += stride) {
        const double a = p[i] - 128.0;
        const double b = p[i + lag] - 128.0;
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
      }
      const double rho = sxy / std::sqrt(sxx * syy);
      std::printf("seed +%llu, lag %d%s: correlation %.5f\n", static_cast<unsigned long long>(c),
                  lag, lag == 1 ? " (one hash's halves)" : "", rho);
      // Standard error ~0.0015 for the 460800 pairs, 0.001 for the rest.
      EXPECT_LT(std::abs(rho), 0.006) << "lag " << lag;
    }
  }
}

TEST(FastSensorNoisePaths, FixedPointPhotometryRoundsAsTheModel) {
  // No noise: every value against the double model x·gain·(1 − v·r²) + bias. The 32-bit fixed
  // point (the factor's row and column parts each in 2^-20) moves a value by at most
  // 255 · 2^-20 ≈ 0.0002 DN before rounding, so (bar exact ties) it rounds as the model does.
  // A 16-bit factor (2^-14, tried: ~0.024 DN) rounded 1 % of the values the other way.
  std::mt19937_64 rng(labmm::test::seed());
  for (const double gain : {1.2, 5.0}) {
    sw::NoiseLevels n;
    n.gain = gain;
    n.bias = -7.3;
    n.vignetting = 0.35;
    sw::FastSensorNoise noise(n);
    v::RenderedFrame f = flat_frame(0, 1.0);
    cv::randu(f.colour, 0, 256);
    const cv::Mat in = f.colour.clone();
    noise.apply(f, rng());
    const double cx = 639 * 0.5;
    const double cy = 479 * 0.5;
    double worst = 0.0;
    std::int64_t off_by_rounding = 0;
    for (int y = 0; y < 480; ++y) {
      for (int x = 0; x < 640; ++x) {
        const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (cx * cx + cy * cy);
        for (int k = 0; k < 3; ++k) {
          const double want = std::clamp(
              in.at<cv::Vec3b>(y, x)[k] * gain * (1.0 - n.vignetting * r2) + n.bias, 0.0, 255.0);
          const int got = f.colour.at<cv::Vec3b>(y, x)[k];
          worst = std::max(worst, std::abs(got - want));
          off_by_rounding += got != static_cast<int>(std::floor(want + 0.5)) ? 1 : 0;
        }
      }
    }
    const double fraction = static_cast<double>(off_by_rounding) / (640.0 * 480.0 * 3.0);
    std::printf("gain %.1f: largest |out - model| %.4f DN, %.4f of values rounded the other way\n",
                gain, worst, fraction);
    EXPECT_LE(worst, 0.5 + 0.001);
    EXPECT_LT(fraction, 0.0005);
  }
}
