// Mecanum kinematics: the paper's rows in labmm's wheel order, inverse/forward round trips,
// saturation that keeps the direction of motion.
#include "labmm/core/robot/mecanum_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "labmm/test/test_options.hpp"

namespace {

using labmm::core::robot::BaseTwist;
using labmm::core::robot::kFrontLeft;
using labmm::core::robot::kFrontRight;
using labmm::core::robot::kRearLeft;
using labmm::core::robot::kRearRight;
using labmm::core::robot::MecanumGeometry;
using labmm::core::robot::MecanumKinematics;
using labmm::core::robot::WheelSpeeds;

// splitmix64: a seeded generator whose bits we map ourselves (no std distributions).
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
};

constexpr double kR = 0.0759;
constexpr double kL = 0.2755 + 0.319;

TEST(MecanumKinematics, RowsArePapersInLabmmOrder) {
  const MecanumKinematics k;
  // Pure forward: all wheels forward at v/r.
  WheelSpeeds w = k.wheel_speeds({1.0, 0.0, 0.0});
  for (double wi : w) EXPECT_NEAR(wi, 1.0 / kR, 1e-12);
  // Pure left strafe: FL and RR backwards, FR and RL forwards (paper rows 1 and 3 have -1).
  w = k.wheel_speeds({0.0, 1.0, 0.0});
  EXPECT_NEAR(w[kFrontLeft], -1.0 / kR, 1e-12);
  EXPECT_NEAR(w[kFrontRight], 1.0 / kR, 1e-12);
  EXPECT_NEAR(w[kRearLeft], 1.0 / kR, 1e-12);
  EXPECT_NEAR(w[kRearRight], -1.0 / kR, 1e-12);
  // Counter-clockwise turn: left wheels backwards, right wheels forwards, by L/r.
  w = k.wheel_speeds({0.0, 0.0, 1.0});
  EXPECT_NEAR(w[kFrontLeft], -kL / kR, 1e-12);
  EXPECT_NEAR(w[kFrontRight], kL / kR, 1e-12);
  EXPECT_NEAR(w[kRearLeft], -kL / kR, 1e-12);
  EXPECT_NEAR(w[kRearRight], kL / kR, 1e-12);
}

TEST(MecanumKinematics, ForwardIsPseudoInverseClosedForm) {
  const MecanumKinematics k;
  // Closed form of pinv: r/4 [1 1 1 1; -1 1 1 -1; -1/L 1/L -1/L 1/L].
  const double e[3][4] = {{1, 1, 1, 1}, {-1, 1, 1, -1}, {-1 / kL, 1 / kL, -1 / kL, 1 / kL}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(k.forward_jacobian()(i, j), kR / 4 * e[i][j], 1e-12);
  }
  const Eigen::Matrix3d identity = k.forward_jacobian() * k.inverse_jacobian();
  EXPECT_TRUE(identity.isIdentity(1e-12));
}

TEST(MecanumKinematics, RandomRoundTrips) {
  Rng rng{labmm::test::seed()};
  const std::uint64_t cases = labmm::test::case_count(1000);
  for (std::uint64_t c = 0; c < cases; ++c) {
    MecanumGeometry g;
    g.wheel_radius_m = rng.uniform(0.03, 0.2);
    g.half_track_m = rng.uniform(0.1, 0.6);
    g.half_wheelbase_m = rng.uniform(0.1, 0.6);
    const MecanumKinematics k(g);
    const BaseTwist t{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3)};
    const BaseTwist back = k.twist(k.wheel_speeds(t));
    ASSERT_NEAR(back.vx_mps, t.vx_mps, 1e-9) << "case " << c;
    ASSERT_NEAR(back.vy_mps, t.vy_mps, 1e-9) << "case " << c;
    ASSERT_NEAR(back.omega_radps, t.omega_radps, 1e-9) << "case " << c;
    // Wheel speeds outside the image of J^-1 (slip): the forward map is the least-squares
    // fit, so its residual is orthogonal to every column of J^-1.
    WheelSpeeds w{rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-30, 30),
                  rng.uniform(-30, 30)};
    const WheelSpeeds fit = k.wheel_speeds(k.twist(w));
    const Eigen::Vector4d residual(w[0] - fit[0], w[1] - fit[1], w[2] - fit[2], w[3] - fit[3]);
    const Eigen::Vector3d ortho = k.inverse_jacobian().transpose() * residual;
    ASSERT_LT(ortho.norm(), 1e-9) << "case " << c;
  }
}

TEST(MecanumKinematics, SaturationScalesAllFourAndKeepsDirection) {
  Rng rng{labmm::test::seed() ^ 0x5a5a};
  const MecanumKinematics k;
  const std::uint64_t cases = labmm::test::case_count(1000);
  for (std::uint64_t c = 0; c < cases; ++c) {
    const BaseTwist t{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-4, 4)};
    const double limit = rng.uniform(1.0, 40.0);
    WheelSpeeds w = k.wheel_speeds(t);
    const WheelSpeeds before = w;
    const double scale = MecanumKinematics::saturate(w, limit);
    ASSERT_GT(scale, 0.0);
    ASSERT_LE(scale, 1.0);
    double peak = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      peak = std::fmax(peak, std::fabs(w[i]));
      ASSERT_NEAR(w[i], before[i] * scale, 1e-12);
    }
    ASSERT_LE(peak, limit * (1 + 1e-12));
    if (scale < 1.0) {
      ASSERT_NEAR(peak, limit, 1e-9);
    }
    // The saturated twist is the commanded one scaled: same direction of motion.
    const BaseTwist s = k.twist(w);
    ASSERT_NEAR(s.vx_mps, t.vx_mps * scale, 1e-9);
    ASSERT_NEAR(s.vy_mps, t.vy_mps * scale, 1e-9);
    ASSERT_NEAR(s.omega_radps, t.omega_radps * scale, 1e-9);
  }
}

TEST(MecanumKinematics, SaturationRejectsBadInput) {
  WheelSpeeds w{1, 2, 3, 4};
  EXPECT_EQ(MecanumKinematics::saturate(w, 10.0), 1.0);
  EXPECT_EQ(w[3], 4.0);
  EXPECT_EQ(MecanumKinematics::saturate(w, 0.0), 0.0);
  for (double wi : w) EXPECT_EQ(wi, 0.0);
  w = {1, std::numeric_limits<double>::quiet_NaN(), 3, 4};
  EXPECT_EQ(MecanumKinematics::saturate(w, 10.0), 0.0);
  for (double wi : w) EXPECT_EQ(wi, 0.0);
}

}  // namespace
