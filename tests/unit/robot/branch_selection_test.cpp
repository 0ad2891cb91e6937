// ±2π aliases within limits, the nearest branch, and continuity while tracking.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "labmm/core/robot/branch_selection.hpp"
#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;

TEST(BranchSelection, AliasesStayWithinLimitsAndAreDistinct) {
  const auto m = robot::ur5e_model();
  robot::Joints q;
  q << 0.5, -1.0, 2.0, 0.0, 3.0, -3.0;
  const auto set = robot::aliases_within_limits(m, q);
  EXPECT_EQ(set.count, 64);
  EXPECT_EQ(set.q[0], q);  // the original first
  for (int a = 0; a < set.count; ++a) {
    const auto& v = set.q[static_cast<std::size_t>(a)];
    EXPECT_TRUE((v.array() >= m.q_min_rad.array()).all() &&
                (v.array() <= m.q_max_rad.array()).all());
    EXPECT_LT(
        (robot::fk_flange(m, v).matrix() - robot::fk_flange(m, q).matrix()).cwiseAbs().maxCoeff(),
        1e-12);
    for (int b = 0; b < a; ++b) EXPECT_NE(v, set.q[static_cast<std::size_t>(b)]);
  }
  // Tighter limits on joint 1 remove its aliases.
  auto tight = m;
  tight.q_min_rad[0] = -M_PI;
  tight.q_max_rad[0] = M_PI;
  EXPECT_EQ(robot::aliases_within_limits(tight, q).count, 32);
}

TEST(BranchSelection, NearestBranchIsTheCurrentConfiguration) {
  const auto m = robot::ur5e_model();
  robot::SplitMixRng rng(labmm::test::seed());
  const std::uint64_t cases = labmm::test::case_count(2000);
  std::uint64_t checked = 0;
  for (std::uint64_t n = 0; n < cases; ++n) {
    robot::Joints q;
    for (int i = 0; i < robot::kDof; ++i) q[i] = rng.uniform(-2.0 * M_PI, 2.0 * M_PI);
    const auto s = robot::solve_ik(m, robot::fk_flange(m, q), q[5]);
    if (s.status != robot::IkStatus::kOk) continue;  // a singular pose: no branch to choose
    ++checked;
    const auto nb = robot::nearest_branch(m, s, q, robot::default_branch_weights());
    ASSERT_GE(nb.index, 0);
    EXPECT_LT((nb.q - q).cwiseAbs().maxCoeff(), 1e-7) << "case " << n;
  }
  // Every pose here is reachable (it is the FK of a configuration), so IK fails only near a
  // singularity, a set of measure zero: nearly every case is checked, or IK itself regressed.
  std::printf("nearest branch checked on %llu of %llu random configurations\n",
              static_cast<unsigned long long>(checked), static_cast<unsigned long long>(cases));
  EXPECT_GE(checked, cases * 99 / 100);
}

TEST(BranchSelection, TrackerIsContinuousAcrossTheAngleWrap) {
  // A path whose joint 1 runs through ±π and beyond: the tracker must follow it without a 2π jump
  // (it keeps the alias nearest to the previous output).
  const auto m = robot::ur5e_model();
  robot::Joints q0;
  q0 << 2.5, -1.2, 1.4, -1.0, 1.2, 0.3;
  robot::IkTracker tracker(m, q0, 0.1);
  robot::Joints prev = q0;
  for (int k = 1; k <= 400; ++k) {
    robot::Joints q = q0;
    q[0] += 0.005 * k;  // 2.5 → 4.5 rad, through π
    q[5] -= 0.02 * k;   // 0.3 → -7.7 rad: past -2π, outside (-π, π]
    q[5] = std::max(q[5], -2.0 * M_PI + 0.01);
    ASSERT_EQ(tracker.update(robot::fk_flange(m, q)), robot::IkTracker::Result::kOk) << k;
    EXPECT_LT((tracker.q() - prev).cwiseAbs().maxCoeff(), 0.05) << k;
    EXPECT_LT((tracker.q() - q).cwiseAbs().maxCoeff(), 1e-7) << k;
    prev = tracker.q();
  }
}

TEST(BranchSelection, TrackerRejectsAJump) {
  const auto m = robot::ur5e_model();
  robot::Joints q0;
  q0 << 0.0, -1.2, 1.4, -1.0, 1.2, 0.3;
  robot::IkTracker tracker(m, q0, 0.1);
  robot::Joints far = q0;
  far[0] = 1.5;
  EXPECT_EQ(tracker.update(robot::fk_flange(m, far)), robot::IkTracker::Result::kJumpRejected);
  EXPECT_EQ(tracker.q(), q0);
  robot::Pose out_of_reach = robot::Pose::Identity();
  out_of_reach.translation() << 3.0, 0.0, 0.0;
  EXPECT_EQ(tracker.update(out_of_reach), robot::IkTracker::Result::kUnreachable);
  EXPECT_EQ(tracker.q(), q0);
}
