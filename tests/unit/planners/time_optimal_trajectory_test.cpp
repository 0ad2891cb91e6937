// Time parameterisation: limits at every 500 Hz sample, the end reached at rest, the blend
// within its deviation, and the time-optimal duration of a straight move.
#include <gtest/gtest.h>

#include <cmath>

#include "labmm/planners/motion/rng.hpp"
#include "labmm/planners/motion/time_optimal_trajectory.hpp"
#include "labmm/test/test_options.hpp"

namespace mo = labmm::planners::motion;
using mo::JointVector;

namespace {

void expect_within_limits(const mo::TimeOptimalTrajectory& traj, const mo::TrajectoryLimits& lim,
                          const mo::Path& path) {
  const auto samples = traj.sample_uniform(0.002);
  ASSERT_GE(samples.size(), 2U);
  for (const mo::TrajectorySample& s : samples) {
    for (int j = 0; j < 6; ++j) {
      ASSERT_LE(std::abs(s.qd_rad_s[j]), lim.velocity_rad_s[j] * (1.0 + 1e-9)) << "t " << s.t_s;
      ASSERT_LE(std::abs(s.qdd_rad_s2[j]), lim.acceleration_rad_s2[j] * (1.0 + 1e-9))
          << "t " << s.t_s << " joint " << j;
    }
  }
  EXPECT_LT((samples.front().q_rad - path.front()).norm(), 1e-12);
  EXPECT_LT((samples.back().q_rad - path.back()).norm(), 1e-9);
  EXPECT_LT(samples.back().qd_rad_s.norm(), 1e-9);
  // Between samples the position moves no faster than the velocity limits allow.
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double dt = samples[i].t_s - samples[i - 1].t_s;
    const JointVector dq = (samples[i].q_rad - samples[i - 1].q_rad).cwiseAbs();
    ASSERT_TRUE((dq.array() <= lim.velocity_rad_s.array() * dt * (1.0 + 1e-6) + 1e-12).all());
  }
}

}  // namespace

TEST(TimeOptimalTrajectory, StraightMoveIsBangBang) {
  mo::TrajectoryLimits lim;
  lim.safety_factor = 1.0;
  JointVector b = JointVector::Zero();
  b[0] = 3.0;  // one joint: accelerate at 4 to π, cruise, brake
  const mo::Path path{JointVector::Zero(), b};
  mo::TimeOptimalTrajectory traj;
  ASSERT_TRUE(traj.build(path, lim));
  const double v = lim.velocity_rad_s[0];
  const double a = lim.acceleration_rad_s2[0];
  const double expected = 3.0 / v + v / a;  // trapezoid: cruise distance + two ramps
  EXPECT_NEAR(traj.duration_s(), expected, 1e-3 * expected);
  expect_within_limits(traj, lim, path);
}

TEST(TimeOptimalTrajectory, ShortMoveIsTriangular) {
  mo::TrajectoryLimits lim;
  lim.safety_factor = 1.0;
  JointVector b = JointVector::Zero();
  b[2] = 0.5;
  const mo::Path path{JointVector::Zero(), b};
  mo::TimeOptimalTrajectory traj;
  ASSERT_TRUE(traj.build(path, lim));
  EXPECT_NEAR(traj.duration_s(), 2.0 * std::sqrt(0.5 / 4.0), 1e-3);
}

TEST(TimeOptimalTrajectory, RandomPathsRespectLimitsAndReachTheEnd) {
  mo::Rng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(40);
  for (std::uint64_t c = 0; c < cases; ++c) {
    mo::TrajectoryLimits lim;
    for (int j = 0; j < 6; ++j) {
      lim.velocity_rad_s[j] = rng.uniform(0.5, 3.2);
      lim.acceleration_rad_s2[j] = rng.uniform(1.0, 10.0);
    }
    lim.max_deviation_rad = c % 5 == 0 ? 0.0 : rng.uniform(0.01, 0.2);
    mo::Path path;
    const int n = 2 + static_cast<int>(rng.below(6));
    JointVector q = JointVector::Zero();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < 6; ++j) {
        q[j] += rng.uniform(-1.0, 1.0);
      }
      path.push_back(q);
    }
    if (c % 7 == 0 && n > 2) {
      path[2] = path[0];  // a reversal: the path must stop there
    }
    mo::TimeOptimalTrajectory traj;
    ASSERT_TRUE(traj.build(path, lim)) << "case " << c;
    SCOPED_TRACE(c);
    expect_within_limits(traj, lim, path);
  }
}

TEST(TimeOptimalTrajectory, BlendsStayWithinTheirDeviation) {
  mo::TrajectoryLimits lim;
  lim.max_deviation_rad = 0.05;
  JointVector b = JointVector::Zero();
  b[0] = 1.0;
  JointVector c = b;
  c[1] = 1.0;
  const mo::Path path{JointVector::Zero(), b, c};
  mo::TimeOptimalTrajectory traj;
  ASSERT_TRUE(traj.build(path, lim));
  double closest_to_corner = 1e9;
  for (const auto& s : traj.sample_uniform(0.002)) {
    closest_to_corner = std::min(closest_to_corner, (s.q_rad - b).norm());
  }
  EXPECT_LE(closest_to_corner, 0.05 + 1e-3);
  EXPECT_GT(closest_to_corner, 0.01);  // it did cut the corner
  // Cutting the corner beats stopping there.
  mo::TrajectoryLimits stop = lim;
  stop.max_deviation_rad = 0.0;
  mo::TimeOptimalTrajectory stopped;
  ASSERT_TRUE(stopped.build(path, stop));
  EXPECT_LT(traj.duration_s(), stopped.duration_s());
}

TEST(TimeOptimalTrajectory, RejectsBadInput) {
  mo::TimeOptimalTrajectory traj;
  EXPECT_FALSE(traj.build({}, {}));
  mo::TrajectoryLimits lim;
  lim.acceleration_rad_s2[3] = 0.0;
  EXPECT_FALSE(traj.build({JointVector::Zero(), JointVector::Ones()}, lim));
}
