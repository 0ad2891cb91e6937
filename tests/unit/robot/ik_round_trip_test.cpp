// IK round trip on seeded random configurations: every returned branch reproduces the pose to
// 1e-9, and the original configuration is among the branches wherever it is not singular.
#include <gtest/gtest.h>

#include <cmath>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;

namespace {

// Off-singularity thresholds for "the original is among the solutions" (docs/robot.md): near a
// singularity the branches merge and the recovered angles lose digits as eps / margin.
constexpr double kMinSin3 = 1e-3;
constexpr double kMinSin5 = 1e-3;
constexpr double kMinShoulderM = 1e-3;
constexpr double kPoseTol = 1e-9;
constexpr double kJointTol = 1e-7;

double pose_error(const robot::Pose& a, const robot::Pose& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

double angle_error(double a, double b) {
  return std::abs(robot::wrap_to_pi(a - b));
}

struct Stats {
  std::uint64_t cases = 0, off_singular = 0, found = 0;
  double worst_pose = 0.0;
};

void round_trip(const robot::ArmModel& m, std::uint64_t seed, Stats& st) {
  robot::SplitMixRng rng(seed);
  st.cases = labmm::test::case_count(20000);
  for (std::uint64_t n = 0; n < st.cases; ++n) {
    robot::Joints q;
    for (int i = 0; i < robot::kDof; ++i) q[i] = rng.uniform(-M_PI, M_PI);
    const robot::Pose T = robot::fk_flange(m, q);
    const auto sol = robot::solve_ik(m, T, q[5]);
    EXPECT_GT(sol.count, 0) << "case " << n;
    for (int k = 0; k < sol.count; ++k) {
      const auto& qk = sol.q[static_cast<std::size_t>(k)];
      for (int i = 0; i < robot::kDof; ++i) {
        ASSERT_TRUE(std::isfinite(qk[i]));
        ASSERT_GT(qk[i], -M_PI);
        ASSERT_LE(qk[i], M_PI);
      }
      const double e = pose_error(robot::fk_flange(m, qk), T);
      st.worst_pose = std::max(st.worst_pose, e);
      ASSERT_LT(e, kPoseTol) << "case " << n << " branch " << k;
    }
    const double shoulder = m.dh.a_m[1] * std::cos(q[1]) + m.dh.a_m[2] * std::cos(q[1] + q[2]) +
                            m.dh.d_m[4] * std::sin(q[1] + q[2] + q[3]);
    if (std::abs(std::sin(q[2])) < kMinSin3 || std::abs(std::sin(q[4])) < kMinSin5 ||
        std::abs(shoulder) < kMinShoulderM)
      continue;
    ++st.off_singular;
    EXPECT_EQ(sol.status, robot::IkStatus::kOk);
    EXPECT_EQ(sol.count % 2, 0);  // off-singular, elbow branches come in pairs
    bool found = false;
    for (int k = 0; k < sol.count && !found; ++k) {
      double worst = 0.0;
      for (int i = 0; i < robot::kDof; ++i)
        worst = std::max(worst, angle_error(sol.q[static_cast<std::size_t>(k)][i], q[i]));
      found = worst < kJointTol;
    }
    if (found) ++st.found;
    EXPECT_TRUE(found) << "case " << n << ": original configuration not among the branches";
  }
}

}  // namespace

TEST(IkRoundTrip, Ur5eEveryBranchReproducesThePose) {
  Stats st;
  round_trip(robot::ur5e_model(), labmm::test::seed(), st);
  std::printf("ur5e: %llu cases, %llu off-singular, %llu originals found, worst pose error %.3g\n",
              static_cast<unsigned long long>(st.cases),
              static_cast<unsigned long long>(st.off_singular),
              static_cast<unsigned long long>(st.found), st.worst_pose);
  EXPECT_EQ(st.found, st.off_singular);
}

TEST(IkRoundTrip, Ur5EveryBranchReproducesThePose) {
  Stats st;
  round_trip(robot::ur5_model(), labmm::test::seed() + 77, st);
  std::printf("ur5: %llu cases, %llu off-singular, %llu originals found, worst pose error %.3g\n",
              static_cast<unsigned long long>(st.cases),
              static_cast<unsigned long long>(st.off_singular),
              static_cast<unsigned long long>(st.found), st.worst_pose);
  EXPECT_EQ(st.found, st.off_singular);
}
