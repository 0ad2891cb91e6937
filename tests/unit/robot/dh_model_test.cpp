// The DH tables, limits and names; and the size of the source paper's table error.
#include <gtest/gtest.h>

#include <cmath>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;

TEST(DhModel, NamesLimitsAndStructure) {
  const auto e = robot::model_by_name("ur5e");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->name, "ur5e");
  EXPECT_DOUBLE_EQ(e->dh.d_m[0], 0.1625);
  EXPECT_DOUBLE_EQ(e->dh.d_m[5], 0.0996);
  EXPECT_TRUE(e->nominal_ur);
  EXPECT_DOUBLE_EQ(e->q_max_rad[3], 2.0 * M_PI);
  EXPECT_DOUBLE_EQ(e->q_min_rad[0], -2.0 * M_PI);
  EXPECT_DOUBLE_EQ(e->qd_max_rad_s[5], M_PI);
  const auto u = robot::model_by_name("ur5");
  ASSERT_TRUE(u.has_value());
  EXPECT_DOUBLE_EQ(u->dh.d_m[4], 0.09465);
  EXPECT_FALSE(robot::model_by_name("ur10").has_value());
  auto edited = *e;
  edited.dh.d_m[1] = 0.001;
  edited.finalize();
  EXPECT_FALSE(edited.nominal_ur);
}

TEST(DhModel, PaperTableIsTheUr5WithD5MistypedAndMissesAUr5eByAbout80mm) {
  // The source paper's table: labelled UR5e, UR5 values, d5 typed 0.09456 (UR5: 0.09465).
  auto paper = robot::ur5e_model();
  paper.dh.d_m = {0.08916, 0.0, 0.0, 0.10915, 0.09456, 0.0823};
  paper.dh.a_m[2] = -0.39225;
  paper.finalize();
  const auto ur5e = robot::ur5e_model();
  const auto ur5 = robot::ur5_model();
  robot::SplitMixRng rng(labmm::test::seed());
  double sum = 0.0;
  double worst_vs_ur5 = 0.0;
  const auto n = labmm::test::case_count(10000);
  for (std::uint64_t k = 0; k < n; ++k) {
    robot::Joints q;
    for (int i = 0; i < robot::kDof; ++i) q[i] = rng.uniform(-M_PI, M_PI);
    const Eigen::Vector3d p = robot::fk_flange(paper, q).translation();
    sum += (robot::fk_flange(ur5e, q).translation() - p).norm();
    worst_vs_ur5 = std::max(worst_vs_ur5, (robot::fk_flange(ur5, q).translation() - p).norm());
  }
  const double mean = sum / static_cast<double>(n);
  std::printf("paper table vs UR5e: mean flange error %.4f m; vs UR5: max %.6f m\n", mean,
              worst_vs_ur5);
  EXPECT_GT(mean, 0.07);
  EXPECT_LT(mean, 0.09);
  EXPECT_LT(worst_vs_ur5, 2e-4);  // only the d5 typo (0.09 mm)
}
