// detail::sin_cos against the standard library: within 2 ulp of |1| over the joint range and
// beyond, exact quadrants, and the fallback for huge and non-finite angles.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "labmm/core/robot/detail/sin_cos.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;

TEST(SinCos, MatchesTheStandardLibrary) {
  robot::SplitMixRng rng(labmm::test::seed());
  double worst = 0.0;
  const auto n = labmm::test::case_count(200000);
  for (std::uint64_t k = 0; k < n; ++k) {
    // Mostly the joint range, sometimes far beyond it.
    const double x =
        k % 10 == 0 ? rng.uniform(-4.0e5, 4.0e5) : rng.uniform(-4.0 * M_PI, 4.0 * M_PI);
    double s = 0.0;
    double c = 0.0;
    robot::detail::sin_cos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  std::printf("worst |error| %.3g over %llu angles\n", worst, static_cast<unsigned long long>(n));
  EXPECT_LE(worst, 4.5e-16);
}

TEST(SinCos, QuadrantsAndSpecialValues) {
  double s = 1.0;
  double c = 0.0;
  robot::detail::sin_cos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  for (int q = -8; q <= 8; ++q) {
    const double x = q * M_PI / 2.0;
    robot::detail::sin_cos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 1e-15) << q;
    EXPECT_NEAR(c, std::cos(x), 1e-15) << q;
  }
  robot::detail::sin_cos(1.0e7, s, c);
  EXPECT_EQ(s, std::sin(1.0e7));
  EXPECT_EQ(c, std::cos(1.0e7));
  robot::detail::sin_cos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  robot::detail::sin_cos(std::numeric_limits<double>::infinity(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}
