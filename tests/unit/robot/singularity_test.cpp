// Sweeps through each singularity of the UR arm: IK stays finite, every returned branch
// reproduces the pose, and the status names the singularity once the pose is on it (thresholds in
// inverse_kinematics.hpp). Also: unreachable and malformed poses give a status, never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/jacobian.hpp"

namespace robot = labmm::core::robot;

namespace {

const robot::ArmModel kModel = robot::ur5e_model();

// Pose error tolerance: looser than the round-trip test's 1e-9 only where a branch is computed
// from a clamped cosine, whose rounding error grows as sqrt(eps).
constexpr double kPoseTol = 1e-9;

void check_all_branches(const robot::Pose& T, const robot::IkSolutions& s, double tol,
                        const char* what, double x) {
  for (int k = 0; k < s.count; ++k) {
    const auto& q = s.q[static_cast<std::size_t>(k)];
    ASSERT_TRUE(q.allFinite()) << what << " at " << x;
    const double e = (robot::fk_flange(kModel, q).matrix() - T.matrix()).cwiseAbs().maxCoeff();
    EXPECT_LT(e, tol) << what << " at " << x << " branch " << k;
  }
}

robot::Joints base_q() {
  robot::Joints q;
  q << 0.4, -1.1, 1.2, -0.9, 1.0, 0.3;
  return q;
}

}  // namespace

TEST(Singularity, WristSweepStaysFiniteAndFlagsTheSingularPose) {
  for (const double q5_base : {0.0, M_PI}) {
    for (int e = 1; e <= 17; ++e) {
      const double eps = e == 17 ? 0.0 : std::pow(10.0, -e);
      for (const double sign : {1.0, -1.0}) {
        robot::Joints q = base_q();
        q[4] = q5_base + sign * eps;
        const robot::Pose T = robot::fk_flange(kModel, q);
        const auto s = robot::solve_ik(kModel, T, 0.3);
        ASSERT_GT(s.count, 0) << "q5 = " << q[4];
        check_all_branches(T, s, kPoseTol, "wrist", q[4]);
        const double s5 = std::abs(std::sin(q[4]));
        if (s5 > 0.5 * robot::kWristSingularSin && s5 < 2.0 * robot::kWristSingularSin) continue;
        if (s5 < robot::kWristSingularSin) {
          EXPECT_EQ(s.status, robot::IkStatus::kSingularWrist) << "q5 = " << q[4];
          // θ6 comes from the hint on the singular branches (the other shoulder branch has
          // another θ5), and the pose is still met exactly.
          int hinted = 0;
          for (int k = 0; k < s.count; ++k) {
            const auto& v = s.q[static_cast<std::size_t>(k)];
            if (std::abs(std::sin(v[4])) > robot::kWristSingularSin) continue;
            EXPECT_NEAR(v[5], 0.3, 1e-12);
            ++hinted;
          }
          EXPECT_GT(hinted, 0);
        } else {
          EXPECT_EQ(s.status, robot::IkStatus::kOk) << "q5 = " << q[4];
        }
      }
    }
  }
}

TEST(Singularity, WristHintIsHonoured) {
  robot::Joints q = base_q();
  q[4] = 0.0;
  const robot::Pose T = robot::fk_flange(kModel, q);
  for (const double hint : {-3.0, -1.0, 0.0, 2.0, 3.1}) {
    const auto s = robot::solve_ik(kModel, T, hint);
    ASSERT_EQ(s.status, robot::IkStatus::kSingularWrist);
    ASSERT_GT(s.count, 0);
    check_all_branches(T, s, kPoseTol, "wrist hint", hint);
    int hinted = 0;
    for (int k = 0; k < s.count; ++k) {
      const auto& v = s.q[static_cast<std::size_t>(k)];
      if (std::abs(std::sin(v[4])) > robot::kWristSingularSin) continue;
      EXPECT_NEAR(v[5], robot::wrap_to_pi(hint), 1e-12);
      ++hinted;
    }
    EXPECT_GT(hinted, 0);
  }
}

TEST(Singularity, ElbowSweepMergesBranchesAtFullStretch) {
  for (const double q3_base : {0.0, M_PI}) {
    for (int e = 1; e <= 17; ++e) {
      const double eps = e == 17 ? 0.0 : std::pow(10.0, -e);
      robot::Joints q = base_q();
      q[2] = q3_base + eps;
      const robot::Pose T = robot::fk_flange(kModel, q);
      const auto s = robot::solve_ik(kModel, T, q[5]);
      ASSERT_GT(s.count, 0) << "q3 = " << q[2];
      // A clamped cosine near full stretch loses digits as sqrt(eps): 1e-8 m there.
      check_all_branches(T, s, eps < 1e-6 ? 1e-7 : kPoseTol, "elbow", q[2]);
      if (eps == 0.0) {
        EXPECT_EQ(s.status, robot::IkStatus::kSingularElbow);
        EXPECT_LT(s.count, 8);
      }
    }
  }
}

TEST(Singularity, ShoulderSweepMergesTheJoint1Branches) {
  // Put the wrist point at distance d4 from the joint-1 axis: choose θ2 so that the shoulder
  // factor a2·cos θ2 + a3·cos θ23 + d5·sin θ234 crosses zero, then approach the root.
  robot::Joints q = base_q();
  auto factor = [&](double q2) {
    robot::Joints v = q;
    v[1] = q2;
    return robot::singularity_margins(kModel, v).shoulder_m *
           ((kModel.dh.a_m[1] * std::cos(q2) + kModel.dh.a_m[2] * std::cos(q2 + v[2]) +
             kModel.dh.d_m[4] * std::sin(q2 + v[2] + v[3])) >= 0.0
                ? 1.0
                : -1.0);
  };
  // Bisection for the root on a bracket found by scanning.
  double lo = -M_PI;
  double hi = lo;
  for (double x = -M_PI; x < M_PI; x += 0.01) {
    if (factor(x) * factor(x + 0.01) <= 0.0) {
      lo = x;
      hi = x + 0.01;
      break;
    }
  }
  ASSERT_LT(lo, hi);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (factor(lo) * factor(mid) <= 0.0 ? hi : lo) = mid;
  }
  for (int e = 1; e <= 17; ++e) {
    const double eps = e == 17 ? 0.0 : std::pow(10.0, -e);
    q[1] = lo + eps;
    const robot::Pose T = robot::fk_flange(kModel, q);
    const auto s = robot::solve_ik(kModel, T, q[5]);
    ASSERT_GT(s.count, 0) << "eps " << eps;
    check_all_branches(T, s, 1e-7, "shoulder", eps);
    // The IK sees the factor through FK's rounding (~1e-16 m relative): assert only clearly
    // inside the threshold.
    if (robot::singularity_margins(kModel, q).shoulder_m < 0.1 * robot::kShoulderSingularM) {
      EXPECT_EQ(s.status, robot::IkStatus::kSingularShoulder);
      EXPECT_LE(s.count, 4);
    }
  }
}

TEST(Singularity, UnreachableAndMalformedPosesGiveAStatus) {
  robot::Pose far = robot::Pose::Identity();
  far.translation() << 2.0, 0.0, 0.5;
  auto s = robot::solve_ik(kModel, far);
  EXPECT_EQ(s.status, robot::IkStatus::kUnreachable);
  EXPECT_EQ(s.count, 0);

  // The wrist point on the joint-1 axis is closer than d4 to it: unreachable for a UR arm.
  robot::Pose inside = robot::Pose::Identity();
  inside.translation() << 0.0, 0.0, 0.5 + kModel.dh.d_m[5];
  s = robot::solve_ik(kModel, inside);
  EXPECT_EQ(s.status, robot::IkStatus::kUnreachable);

  robot::Pose nan_pose = robot::Pose::Identity();
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  s = robot::solve_ik(kModel, nan_pose);
  EXPECT_EQ(s.status, robot::IkStatus::kUnreachable);
  EXPECT_EQ(s.count, 0);
  s = robot::solve_ik(kModel, far, std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.count, 0);
}

TEST(Singularity, ReachBoundarySweep) {
  // Stretch the arm towards and past full reach along one direction: solutions stay finite and
  // exact while reachable, then the status turns unreachable.
  robot::Joints q = base_q();
  q[2] = 0.0;
  const robot::Pose T0 = robot::fk_flange(kModel, q);
  const Eigen::Vector3d dir =
      (T0.translation() - Eigen::Vector3d(0.0, 0.0, kModel.dh.d_m[0])).normalized();
  bool seen_unreachable = false;
  for (int k = -20; k <= 20; ++k) {
    robot::Pose T = T0;
    T.translation() += dir * (1e-4 * k);
    const auto s = robot::solve_ik(kModel, T, q[5]);
    check_all_branches(T, s, 1e-7, "reach", k);
    if (s.count == 0) {
      EXPECT_EQ(s.status, robot::IkStatus::kUnreachable);
      seen_unreachable = true;
    }
  }
  EXPECT_TRUE(seen_unreachable);
}
