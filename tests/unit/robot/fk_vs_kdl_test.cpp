// FK against an independent implementation: orocos-kdl's ChainFkSolverPos_recursive on a chain
// built from the same DH table (KDL::Frame::DH is the standard convention).
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;

namespace {

KDL::Chain kdl_chain(const robot::ArmModel& m) {
  KDL::Chain chain;
  for (std::size_t i = 0; i < robot::kDof; ++i) {
    // Joint offset = the DH θ offset, so KDL sees the same joint angles as labmm.
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Joint::RotZ, 1.0, m.dh.theta_offset_rad[i]),
                     KDL::Frame::DH(m.dh.a_m[i], m.dh.alpha_rad[i], m.dh.d_m[i], 0.0)));
  }
  return chain;
}

double max_abs_diff(const robot::Pose& T, const KDL::Frame& f) {
  double err = 0.0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(T.linear()(r, c) - f.M(r, c)));
    err = std::max(err, std::abs(T.translation()[r] - f.p[r]));
  }
  return err;
}

void compare_with_kdl(const robot::ArmModel& m, std::uint64_t seed_offset) {
  const KDL::Chain chain = kdl_chain(m);
  KDL::ChainFkSolverPos_recursive fk(chain);
  robot::SplitMixRng rng(labmm::test::seed() + seed_offset);
  const auto cases = labmm::test::case_count(10000);
  double worst = 0.0;
  KDL::JntArray qk(robot::kDof);
  robot::LinkFrames frames;
  for (std::uint64_t n = 0; n < cases; ++n) {
    robot::Joints q;
    for (int i = 0; i < robot::kDof; ++i) q[i] = rng.uniform(m.q_min_rad[i], m.q_max_rad[i]);
    for (unsigned i = 0; i < robot::kDof; ++i) qk(i) = q[static_cast<int>(i)];
    robot::fk_all_links(m, q, frames);
    for (int link = 1; link <= robot::kDof; ++link) {
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(qk, f, link), 0);
      worst = std::max(worst, max_abs_diff(frames[static_cast<std::size_t>(link)], f));
    }
    worst = std::max(worst,
                     (robot::fk_flange(m, q).matrix() - frames[6].matrix()).cwiseAbs().maxCoeff());
  }
  ::testing::Test::RecordProperty("worst_abs_error", std::to_string(worst));
  EXPECT_LT(worst, 1e-12) << m.name << " over " << cases << " configurations";
}

}  // namespace

TEST(FkVsKdl, Ur5eAllLinkFrames) {
  compare_with_kdl(robot::ur5e_model(), 0);
}

TEST(FkVsKdl, Ur5AllLinkFrames) {
  compare_with_kdl(robot::ur5_model(), 1000);
}

TEST(FkVsKdl, HomePoseOfUr5eIsStraightUp) {
  // q = 0 for a UR arm: the arm lies horizontal along -x of the DH base (a2, a3 < 0), the flange
  // at x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
  const auto m = robot::ur5e_model();
  const robot::Pose T = robot::fk_flange(m, robot::Joints::Zero());
  EXPECT_NEAR(T.translation().x(), -0.425 - 0.3922, 1e-12);
  EXPECT_NEAR(T.translation().y(), -(0.1333 + 0.0996), 1e-12);
  EXPECT_NEAR(T.translation().z(), 0.1625 - 0.0997, 1e-12);
}
