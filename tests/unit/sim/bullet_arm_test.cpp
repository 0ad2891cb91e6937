// The Bullet world's UR5e is core/robot's DH model: Bullet's flange equals fk_flange for random
// joint angles (a wrong offset, axis or rotation order would not), and the velocity motors hold
// the arm still against gravity.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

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

// The motors themselves: every step solved (with the hand in free space the default path would
// integrate the commanded zero velocity and hold the arm trivially).
TEST(BulletArm, MotorsHoldTheArmAgainstGravity) {
  sw::Scenario s;
  const sw::CellGeometry g(s);
  sw::BulletPhysics physics(s, g, {}, sw::BulletOptions{.kinematic_free_motion = false});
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
    // Odd cases solve every step (the gear constraint at work), even ones take the default path.
    sw::BulletPhysics physics(s, g, {}, sw::BulletOptions{.kinematic_free_motion = c % 2 == 0});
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

// Free motion on the kinematic path (the default) against every sub-step solved by Bullet's
// multibody solver (the reference): the same smooth joint-velocity commands (seeded amplitudes and
// frequencies, accelerations up to ~3 rad/s²) and a closing hand in free space, open loop for 3 s.
// The paths may differ by what the solver leaves unconverged (its 30 iterations let the motors sag
// ~1 mrad against gravity) and by any torque limit the motors hit; a wrong integration order, sign
// or finger clamp would show as a drift.
TEST(BulletArm, KinematicFreeMotionMatchesTheMotors) {
  labmm::core::robot::SplitMixRng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(2);
  for (std::uint64_t c = 0; c < cases; ++c) {
    sw::Scenario s;
    const sw::CellGeometry g(s);
    sw::BulletPhysics fast(s, g, {});
    sw::BulletPhysics reference(s, g, {}, sw::BulletOptions{.kinematic_free_motion = false});
    std::array<double, 6> amp{};
    std::array<double, 6> omega{};
    for (std::size_t j = 0; j < 6; ++j) {
      amp[j] = rng.uniform(-0.4, 0.4);
      omega[j] = rng.uniform(1.0, 6.0);
    }
    labmm::drivers::sim::Joints q{};
    labmm::drivers::sim::Joints qd{};
    sw::Actuation a;
    a.grip_force_n = 40.0;
    a.finger_speed_mps = 0.1;
    double worst_arm = 0.0;
    double worst_finger = 0.0;
    const int steps = 3000;
    for (int k = 0; k < steps; ++k) {
      const double t = k * 1e-3;
      a.finger_opening_m = std::max(0.01, 0.05 - 0.02 * t);  // closing at 20 mm/s to 10 mm
      a.finger_target_m = a.finger_opening_m;
      if (k % 2 == 0) {
        labmm::drivers::sim::Joints cmd{};
        for (std::size_t j = 0; j < 6; ++j) cmd[j] = amp[j] * std::sin(omega[j] * t);
        fast.step(cmd, 0.002, q, qd);
        reference.step(cmd, 0.002, q, qd);
      }
      fast.advance(k * 1'000'000LL, 0.001, a);
      reference.advance(k * 1'000'000LL, 0.001, a);
      for (std::size_t j = 0; j < 6; ++j) {
        worst_arm = std::max(worst_arm, std::abs(fast.arm_q()[j] - reference.arm_q()[j]));
      }
      for (int f = 0; f < 2; ++f) {
        worst_finger = std::max(
            worst_finger, std::abs(fast.finger_position_m(f) - reference.finger_position_m(f)));
      }
    }
    // The motion stays in free space, so the fast cell took the kinematic path throughout (all
    // but its first step) and the reference never did.
    EXPECT_GE(fast.kinematic_steps(), static_cast<std::uint64_t>(steps - 1)) << "case " << c;
    EXPECT_EQ(reference.kinematic_steps(), 0U) << "case " << c;
    EXPECT_LT(worst_arm, 3e-3) << "case " << c;
    EXPECT_LT(worst_finger, 2e-4) << "case " << c;
    EXPECT_NEAR(fast.finger_position_m(0), 0.005, 1e-4) << "case " << c;
    std::printf("case %llu: worst joint difference %.3f mrad, finger %.4f mm\n",
                static_cast<unsigned long long>(c), worst_arm * 1e3, worst_finger * 1e3);
  }
}

// A velocity jump the shoulder's 150 N·m cannot make in one sub-step (0 -> 1 rad/s; the motor
// needs ~20 ms): the free-motion rule must leave it to Bullet's torque-limited motors, or the
// kinematic path would jump at once and lead the motors by ~10 mrad.
TEST(BulletArm, TorqueLimitedChangesAreLeftToTheMotors) {
  sw::Scenario s;
  const sw::CellGeometry g(s);
  sw::BulletPhysics fast(s, g, {});
  sw::BulletPhysics reference(s, g, {}, sw::BulletOptions{.kinematic_free_motion = false});
  labmm::drivers::sim::Joints q{};
  labmm::drivers::sim::Joints qd{};
  sw::Actuation a;
  a.finger_opening_m = 0.05;
  a.finger_target_m = 0.05;
  double worst = 0.0;
  std::uint64_t solved_before = 0;
  for (int k = 0; k < 400; ++k) {
    if (k == 100) solved_before = fast.dynamic_steps();
    if (k % 2 == 0) {
      labmm::drivers::sim::Joints cmd{};
      cmd[1] = k >= 100 ? -1.0 : 0.0;  // lift the upper arm, from rest, at once
      fast.step(cmd, 0.002, q, qd);
      reference.step(cmd, 0.002, q, qd);
    }
    fast.advance(k * 1'000'000LL, 0.001, a);
    reference.advance(k * 1'000'000LL, 0.001, a);
    worst = std::max(worst, std::abs(fast.arm_q()[1] - reference.arm_q()[1]));
  }
  EXPECT_GT(fast.dynamic_steps() - solved_before, 10U);  // the ramp-up was solved
  EXPECT_GT(fast.kinematic_steps(), 250U);               // and the steady motion was not
  EXPECT_LT(worst, 3e-3);
  EXPECT_LT(fast.arm_q()[1], s.robot.arm_q_rad[1] - 0.2);  // it did move: ~0.3 rad
}

}  // namespace

namespace {

// Steps the cell for 20 ms with the arm commanded still, then reads the tool-contact hook.
bool tool_contact_after_a_moment(sw::BulletPhysics& physics) {
  labmm::drivers::sim::Joints q{};
  labmm::drivers::sim::Joints qd{};
  sw::Actuation a;
  a.finger_opening_m = 0.05;
  a.finger_target_m = 0.05;
  for (int k = 0; k < 20; ++k) {
    if (k % 2 == 0) physics.step(labmm::drivers::sim::Joints{}, 0.002, q, qd);
    physics.advance(k * 1'000'000LL, 0.001, a);
  }
  return physics.tool_in_contact();
}

// The UR emulator's tool contact reads the Bullet world's contacts: the hand in free space
// touches nothing; with the table top raised through the hand, it touches the table.
TEST(BulletArm, ToolContactComesFromTheWorldsContacts) {
  const sw::Scenario free_space;
  const sw::CellGeometry g(free_space);
  sw::BulletPhysics clear(free_space, g, {});
  EXPECT_FALSE(tool_contact_after_a_moment(clear));

  sw::Scenario s;
  const Eigen::Vector3d flange =
      g.world_T_flange(clear.world_T_base(), free_space.robot.arm_q_rad).translation();
  s.table.x_m = flange.x();
  s.table.y_m = flange.y();
  s.table.height_m = flange.z() + 0.5 * s.table.top_thickness_m;  // the top's slab through it
  s.instruments.clear();
  const sw::CellGeometry g_raised(s);
  sw::BulletPhysics touching(s, g_raised, {});
  EXPECT_TRUE(tool_contact_after_a_moment(touching));
}

}  // namespace
