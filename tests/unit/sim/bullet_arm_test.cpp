// The Bullet world's UR5e is core/robot's DH model: Bullet's flange equals fk_flange for random
// joint angles (a wrong offset, axis or rotation order would not), and the velocity motors hold
// the arm still against gravity.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/drivers/sim/world/bullet_physics.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace sw = labmm::drivers::sim::world;

TEST(BulletArm, FlangeMatchesDhForwardKinematics) {
  labmm::core::robot::SplitMixRng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(20);
  for (std::uint64_t c = 0; c < cases; ++c) {
    sw::Scenario s;
    for (double& q : s.robot.arm_q_rad) q = rng.uniform(-3.0, 3.0);
    s.robot.base_x_m = rng.uniform(-1.0, 1.0);
    s.robot.base_yaw_rad = rng.uniform(-3.0, 3.0);
    const sw::CellGeometry g(s);
    const sw::BulletPhysics physics(s, g, {});
    const Eigen::Isometry3d want = g.world_T_flange(physics.world_T_base(), s.robot.arm_q_rad);
    const Eigen::Isometry3d got = physics.bullet_world_T_flange();
    EXPECT_LT((want.translation() - got.translation()).norm(), 1e-9) << "case " << c;
    EXPECT_LT((want.linear() - got.linear()).norm(), 1e-9) << "case " << c;
  }
}

TEST(BulletArm, MotorsHoldTheArmAgainstGravity) {
  sw::Scenario s;
  const sw::CellGeometry g(s);
  sw::BulletPhysics physics(s, g, {});
  labmm::drivers::sim::Joints q{};
  labmm::drivers::sim::Joints qd{};
  sw::Actuation a;
  a.finger_opening_m = 0.05;
  a.finger_target_m = 0.05;
  for (int k = 0; k < 2000; ++k) {  // 2 s, the controller commanding zero velocity
    if (k % 2 == 0) physics.step(labmm::drivers::sim::Joints{}, 0.002, q, qd);
    physics.advance(k * 1'000'000LL, 0.001, a);
  }
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(physics.arm_q()[i], s.robot.arm_q_rad[i], 2e-3) << "joint " << i;
  }
}

// The Hand-E's rack and pinion: both fingers travel together. While the wrist turns through
// seeded random motions with the hand open, neither finger may sink away from the other (with a
// velocity-only coupling one did, and the "open" hand met the book edge-on).
TEST(BulletArm, FingersStayCoupledWhileTheWristTurns) {
  labmm::core::robot::SplitMixRng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(3);
  for (std::uint64_t c = 0; c < cases; ++c) {
    sw::Scenario s;
    const sw::CellGeometry g(s);
    sw::BulletPhysics physics(s, g, {});
    labmm::drivers::sim::Joints q{};
    labmm::drivers::sim::Joints qd{};
    sw::Actuation a;
    a.finger_opening_m = 0.05;
    a.finger_target_m = 0.05;
    a.grip_force_n = 60.0;
    labmm::drivers::sim::Joints cmd{};
    double worst = 0.0;
    for (int k = 0; k < 6000; ++k) {  // 6 s; a new wrist speed every 0.5 s
      if (k % 500 == 0) {
        for (std::size_t j = 3; j < 6; ++j) cmd[j] = rng.uniform(-1.2, 1.2);
        cmd[0] = rng.uniform(-0.5, 0.5);
      }
      if (k % 2 == 0) physics.step(cmd, 0.002, q, qd);
      physics.advance(k * 1'000'000LL, 0.001, a);
      worst =
          std::max(worst, std::abs(physics.finger_position_m(0) - physics.finger_position_m(1)));
    }
    EXPECT_LT(worst, 1e-3) << "case " << c;
    EXPECT_GT(physics.finger_position_m(0) + physics.finger_position_m(1), 0.048) << "case " << c;
  }
}

}  // namespace
