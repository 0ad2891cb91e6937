// Jacobian against finite differences of FK, det J against the closed form, manipulability,
// tool-frame Jacobian and joint-limit margins.
#include <gtest/gtest.h>

#include <cmath>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/jacobian.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;

TEST(Jacobian, MatchesCentralDifferencesOfFk) {
  const auto m = robot::ur5e_model();
  robot::SplitMixRng rng(labmm::test::seed());
  const Eigen::Vector3d tcp(0.0, 0.0, 0.15);
  for (std::uint64_t n = 0; n < labmm::test::case_count(500); ++n) {
    robot::Joints q;
    for (int i = 0; i < robot::kDof; ++i) q[i] = rng.uniform(-M_PI, M_PI);
    const robot::Jacobian J = robot::jacobian_base(m, q, tcp);
    constexpr double h = 1e-6;
    for (int i = 0; i < robot::kDof; ++i) {
      robot::Joints qp = q;
      robot::Joints qm = q;
      qp[i] += h;
      qm[i] -= h;
      const robot::Pose Tp = robot::fk_flange(m, qp);
      const robot::Pose Tm = robot::fk_flange(m, qm);
      const Eigen::Vector3d v = (Tp * tcp - Tm * tcp) / (2.0 * h);
      // ω from dR/dq·Rᵀ (skew-symmetric).
      const Eigen::Matrix3d W =
          (Tp.linear() - Tm.linear()) / (2.0 * h) * robot::fk_flange(m, q).linear().transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      EXPECT_LT((J.block<3, 1>(0, i) - v).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LT((J.block<3, 1>(3, i) - w).cwiseAbs().maxCoeff(), 1e-8);
    }
    // Tool frame: the same twist in flange axes.
    const robot::Jacobian Jt = robot::jacobian_tool(m, q, tcp);
    const Eigen::Matrix3d R = robot::fk_flange(m, q).linear();
    EXPECT_LT((R * Jt.topRows<3>() - J.topRows<3>()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((R * Jt.bottomRows<3>() - J.bottomRows<3>()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Jacobian, DeterminantEqualsTheThreeSingularityFactors) {
  for (const auto& m : {robot::ur5e_model(), robot::ur5_model()}) {
    robot::SplitMixRng rng(labmm::test::seed() + 5);
    for (std::uint64_t n = 0; n < labmm::test::case_count(500); ++n) {
      robot::Joints q;
      for (int i = 0; i < robot::kDof; ++i) q[i] = rng.uniform(-M_PI, M_PI);
      const robot::Jacobian J = robot::jacobian_base(m, q);
      const auto margins = robot::singularity_margins(m, q);
      EXPECT_NEAR(std::abs(J.determinant()), std::abs(margins.det_j), 1e-12) << m.name;
      EXPECT_NEAR(robot::manipulability(J), std::abs(margins.det_j), 1e-12);
      // The determinant does not depend on the reference point.
      EXPECT_NEAR(robot::jacobian_base(m, q, Eigen::Vector3d(0.1, -0.2, 0.3)).determinant(),
                  J.determinant(), 1e-12);
    }
  }
}

TEST(Jacobian, MarginsVanishAtEachSingularity) {
  const auto m = robot::ur5e_model();
  robot::Joints q;
  q << 0.3, -1.0, 0.0, -1.0, 1.0, 0.0;
  EXPECT_LT(robot::singularity_margins(m, q).elbow_sin, 1e-15);
  EXPECT_LT(robot::manipulability(robot::jacobian_base(m, q)), 1e-12);
  q << 0.3, -1.0, 1.0, -1.0, 0.0, 0.0;
  EXPECT_LT(robot::singularity_margins(m, q).wrist_sin, 1e-15);
  EXPECT_LT(robot::singularity_margins(m, q).min_normalised, 1e-15);
  q << 0.3, -1.0, 1.0, -1.0, 1.0, 0.0;
  const auto g = robot::singularity_margins(m, q);
  EXPECT_GT(g.min_normalised, 0.01);
}

TEST(Jacobian, JointLimitMargins) {
  const auto m = robot::ur5e_model();
  robot::Joints q;
  q << 0.0, 6.0, -6.0, 2.0 * M_PI, 1.0, -7.0;
  const robot::Joints margin = robot::joint_limit_margins(m, q);
  EXPECT_NEAR(margin[0], 2.0 * M_PI, 1e-12);
  EXPECT_NEAR(margin[1], 2.0 * M_PI - 6.0, 1e-12);
  EXPECT_NEAR(margin[2], 2.0 * M_PI - 6.0, 1e-12);
  EXPECT_NEAR(margin[3], 0.0, 1e-12);
  EXPECT_LT(margin[5], 0.0);  // outside the limits
}
