// The calibrated model: the nominal analytic branches refined by Newton steps reproduce poses of
// a calibrated arm to 1e-10, and recover the original configuration off singularities.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "labmm/core/robot/calibrated_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;

namespace {

// Corrections of the size a UR factory calibration reports (millimetres, milliradians).
robot::DhCalibration random_calibration(robot::SplitMixRng& rng) {
  robot::DhCalibration c;
  for (std::size_t i = 0; i < robot::kDof; ++i) {
    c.delta_theta_rad[i] = rng.uniform(-2e-3, 2e-3);
    c.delta_a_m[i] = rng.uniform(-2e-3, 2e-3);
    c.delta_d_m[i] = rng.uniform(-2e-3, 2e-3);
    c.delta_alpha_rad[i] = rng.uniform(-2e-3, 2e-3);
  }
  return c;
}

constexpr double kMinSin = 0.1;
constexpr double kMinShoulderM = 0.02;

}  // namespace

TEST(CalibratedModel, DeltasMoveTheFlangeAndRoundTripFromTheReportedTable) {
  const auto nominal = robot::ur5e_model();
  robot::SplitMixRng rng(labmm::test::seed());
  const auto c = random_calibration(rng);
  const auto cal = robot::calibrated_model(nominal, c);
  EXPECT_FALSE(cal.nominal_ur);
  EXPECT_TRUE(nominal.nominal_ur);
  robot::Joints q;
  q << 0.1, -1.0, 1.2, -0.7, 1.1, 0.4;
  const double moved =
      (robot::fk_flange(cal, q).translation() - robot::fk_flange(nominal, q).translation()).norm();
  EXPECT_GT(moved, 1e-4);
  const auto back = robot::calibration_from_reported(nominal, cal.dh.theta_offset_rad, cal.dh.a_m,
                                                     cal.dh.d_m, cal.dh.alpha_rad);
  for (std::size_t i = 0; i < robot::kDof; ++i) {
    EXPECT_NEAR(back.delta_theta_rad[i], c.delta_theta_rad[i], 1e-15);
    EXPECT_NEAR(back.delta_a_m[i], c.delta_a_m[i], 1e-15);
    EXPECT_NEAR(back.delta_d_m[i], c.delta_d_m[i], 1e-15);
    EXPECT_NEAR(back.delta_alpha_rad[i], c.delta_alpha_rad[i], 1e-15);
  }
}

TEST(CalibratedModel, NewtonRefinedIkRoundTrip) {
  const auto nominal = robot::ur5e_model();
  robot::SplitMixRng rng(labmm::test::seed() + 3);
  const auto cases = labmm::test::case_count(2000);
  std::uint64_t off_singular = 0;
  std::uint64_t found = 0;
  for (std::uint64_t n = 0; n < cases; ++n) {
    const auto cal = robot::calibrated_model(nominal, random_calibration(rng));
    robot::Joints q;
    for (int i = 0; i < robot::kDof; ++i) q[i] = rng.uniform(-M_PI, M_PI);
    const robot::Pose T = robot::fk_flange(cal, q);
    const auto s = robot::solve_ik_calibrated(cal, nominal, T, q[5]);
    for (int k = 0; k < s.count; ++k) {
      const auto e = robot::pose_error(T, robot::fk_flange(cal, s.q[static_cast<std::size_t>(k)]));
      EXPECT_LT(e.cwiseAbs().maxCoeff(), 1e-10) << "case " << n;
    }
    // Off singularities by a margin that covers the calibration's shift: near a singularity the
    // few-millimetre correction moves the solution by tenths of a radian (dq ≈ δ/margin), and a
    // seed can converge to the neighbouring branch instead (docs/robot.md).
    if (std::abs(std::sin(q[2])) < kMinSin || std::abs(std::sin(q[4])) < kMinSin) continue;
    // A folded elbow (|θ3| > 2.9 rad: the forearm on the upper arm, a self-collision) puts the
    // wrist within centimetres of the shoulder, where millimetre corrections move the solution by
    // tenths of a radian and a seed can converge to a neighbouring branch (docs/robot.md).
    if (std::abs(q[2]) > 3.0) continue;
    const double shoulder = nominal.dh.a_m[1] * std::cos(q[1]) +
                            nominal.dh.a_m[2] * std::cos(q[1] + q[2]) +
                            nominal.dh.d_m[4] * std::sin(q[1] + q[2] + q[3]);
    if (std::abs(shoulder) < kMinShoulderM) continue;
    ++off_singular;
    const std::uint64_t found_before = found;
    for (int k = 0; k < s.count; ++k) {
      const robot::Joints d = s.q[static_cast<std::size_t>(k)] - q;
      double worst = 0.0;
      for (int i = 0; i < robot::kDof; ++i)
        worst = std::max(worst, std::abs(robot::wrap_to_pi(d[i])));
      if (worst < 1e-7) {
        ++found;
        break;
      }
    }
    EXPECT_GT(found, found_before)
        << "case " << n << " q " << q.transpose() << " branches " << s.count;
  }
  std::printf("calibrated: %llu cases, %llu off-singular, %llu originals found\n",
              static_cast<unsigned long long>(cases), static_cast<unsigned long long>(off_singular),
              static_cast<unsigned long long>(found));
  EXPECT_EQ(found, off_singular);
}

TEST(CalibratedModel, TrackingRefinementFromThePreviousConfiguration) {
  const auto nominal = robot::ur5e_model();
  robot::SplitMixRng rng(labmm::test::seed() + 11);
  const auto cal = robot::calibrated_model(nominal, random_calibration(rng));
  robot::Joints q;
  q << 0.3, -1.2, 1.3, -1.0, 1.2, 0.4;
  robot::Joints tracked = q;
  for (int k = 0; k < 200; ++k) {
    q[0] += 0.004;
    q[4] -= 0.003;
    const robot::Pose T = robot::fk_flange(cal, q);
    ASSERT_TRUE(robot::refine_ik_calibrated(cal, T, tracked, 4)) << k;
    EXPECT_LT((tracked - q).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
  robot::Pose far = robot::Pose::Identity();
  far.translation() << 3.0, 0.0, 0.0;
  const robot::Joints before = tracked;
  EXPECT_FALSE(robot::refine_ik_calibrated(cal, far, tracked, 4));
  EXPECT_EQ(tracked, before);
}
