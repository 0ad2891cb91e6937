// SimCell through the REAL drivers: the UR driver reaches kControlling over RTDE/primary/
// dashboard/reverse and moves a joint; the base controller configures the Puma drives over the
// in-memory CAN bus and drives the base; the Hand-E driver activates the gripper over RTU frames,
// closes on the supported book (the fingers stop at its thickness) and the arm lifts it.
#include <gtest/gtest.h>

#include <cmath>

#include "cell_rig.hpp"
#include "labmm/drivers/sim/world/bullet_physics.hpp"

namespace {

using labmm::drivers::sim::world::PhysicsEngine;
using labmm::drivers::sim::world::Scenario;
using labmm::test::CellRig;

// Every test runs on both engines: the kinematic stand-in and the Bullet world.
class SimCellDrivers : public ::testing::TestWithParam<PhysicsEngine> {
 protected:
  Scenario scenario() const {
    Scenario s;
    s.physics.engine = GetParam();
    return s;
  }
};

TEST_P(SimCellDrivers, UrDriverReachesControllingAndMovesAJoint) {
  CellRig rig(scenario());
  ASSERT_TRUE(rig.run_until(
      [&] { return rig.ur.phase() == labmm::drivers::ur::UrDriverPhase::kControlling; }, 3000));
  const auto q0 = rig.cell.truth().arm_q_rad;
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(q0[i], Scenario{}.robot.arm_q_rad[i], 1e-4);  // Bullet's arm sags by ~1e-6
  }
  auto goal = rig.ur.state().q_rad;
  goal[0] += 0.3;
  rig.servo_to(goal, 1.5);
  const auto q1 = rig.cell.truth().arm_q_rad;
  EXPECT_NEAR(q1[0] - q0[0], 0.3, 2e-3);
  for (std::size_t i = 1; i < 6; ++i) {
    EXPECT_NEAR(q1[i], q0[i], 1e-4) << "joint " << i;
  }
  // What the driver reads back over RTDE is the simulated arm.
  EXPECT_NEAR(rig.ur.state().q_rad[0], q1[0], 1e-3);
}

TEST_P(SimCellDrivers, BaseControllerDrivesTheBase) {
  CellRig rig(scenario());
  rig.base.start(rig.cell.clock().now_ns());
  ASSERT_TRUE(rig.run_until(
      [&] { return rig.base.state().mode == labmm::core::runtime::BaseMode::kRunning; }, 2000));
  const double x0 = rig.cell.truth().base_x_m;
  for (int k = 0; k < 1000; ++k) {  // 2 s at 0.2 m/s forward
    rig.base.set_command({rig.cell.clock().now_ns(), 0.2, 0.0, 0.0});
    rig.frame();
  }
  const auto t = rig.cell.truth();
  EXPECT_GT(t.base_x_m - x0, 0.30);
  EXPECT_LT(t.base_x_m - x0, 0.41);
  EXPECT_NEAR(t.base_y_m, 0.0, 1e-3);
  EXPECT_NEAR(t.base_yaw_rad, 0.0, 1e-3);
  // The controller's odometry (from the drives' encoders) agrees with the simulated base.
  EXPECT_NEAR(rig.base.odometry().x_m, t.base_x_m, 0.01);
}

// The arm's start joints with the fingers astride the book's overhanging edge: tool z along
// world +x (towards the table), the fingers closing vertically.
std::array<double, 6> grasp_q(const Scenario& s, double lift_m) {
  const double edge_x = s.object.x_m - s.object.height_m * 0.5;  // yaw -90°: height along x
  Eigen::Isometry3d world_T_tcp = Eigen::Isometry3d::Identity();
  world_T_tcp.linear().col(0) = Eigen::Vector3d::UnitY();
  world_T_tcp.linear().col(1) = Eigen::Vector3d::UnitZ();
  world_T_tcp.linear().col(2) = Eigen::Vector3d::UnitX();
  world_T_tcp.translation() = Eigen::Vector3d(
      edge_x + 0.025, s.object.y_m, s.table.height_m + s.object.thickness_m * 0.5 + lift_m);
  const Eigen::Isometry3d arm_T_world =
      Eigen::Isometry3d(
          Eigen::Translation3d(s.robot.mount_x_m, s.robot.mount_y_m, s.robot.mount_z_m))
          .inverse();
  const Eigen::Isometry3d flange =
      arm_T_world * world_T_tcp * Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.15));
  std::array<double, 6> q{};
  EXPECT_TRUE(labmm::test::nearest_ik(flange, s.robot.arm_q_rad, q));
  return q;
}

TEST_P(SimCellDrivers, HandeClosesOnTheSupportedBookAndTheArmLiftsIt) {
  Scenario s = scenario();
  s.motion.waypoints.clear();  // the book rests
  s.robot.arm_q_rad = grasp_q(s, 0.0);
  CellRig rig(s);
  ASSERT_TRUE(rig.run_until(
      [&] { return rig.ur.phase() == labmm::drivers::ur::UrDriverPhase::kControlling; }, 3000));
  rig.gripper.activate();
  ASSERT_TRUE(
      rig.run_until([&] { return rig.gripper.status().activated && !rig.gripper.busy(); }, 3000));
  EXPECT_NEAR(rig.cell.truth().finger_opening_m, 0.05, 1e-6);
  EXPECT_FALSE(rig.cell.truth().object_between_fingers);
  ASSERT_TRUE(rig.gripper.close(0.05, 60.0));
  ASSERT_TRUE(rig.run_until([&] { return !rig.gripper.busy(); }, 3000));
  EXPECT_TRUE(rig.gripper.status().holding);
  const auto held = rig.cell.truth();
  EXPECT_NEAR(held.finger_opening_m, s.object.thickness_m, 1e-3);
  EXPECT_TRUE(held.object_between_fingers);
  EXPECT_NEAR(held.object_lift_m, 0.0, 1e-6);

  rig.servo_to(grasp_q(s, 0.07), 2.0);
  rig.run(1000);  // held for 2 s more
  const auto lifted = rig.cell.truth();
  EXPECT_GT(lifted.object_lift_m, 0.05);
  EXPECT_TRUE(lifted.object_between_fingers);
  EXPECT_TRUE(rig.gripper.status().holding);

  // Put it back down and let go: it rests on the table again.
  rig.servo_to(grasp_q(s, 0.0), 2.0);
  ASSERT_TRUE(rig.gripper.open(0.05, 60.0));
  ASSERT_TRUE(rig.run_until([&] { return !rig.gripper.busy(); }, 3000));
  rig.run(250);
  EXPECT_FALSE(rig.cell.truth().object_between_fingers);
  EXPECT_NEAR(rig.cell.truth().object_lift_m, 0.0, 2e-3);

  // Bullet: once the book lies still on the table with the open hand clear of it, the world is
  // back on the free-motion path, and the book stays exactly where it came to rest.
  if (const auto* bullet =
          dynamic_cast<const labmm::drivers::sim::world::BulletPhysics*>(&rig.cell.physics())) {
    const Eigen::Isometry3d rest = rig.cell.truth().world_T_object;
    const std::uint64_t kinematic = bullet->kinematic_steps();
    const std::uint64_t dynamic = bullet->dynamic_steps();
    rig.run(250);  // 0.5 s
    EXPECT_GE(bullet->kinematic_steps() - kinematic, 490U);
    EXPECT_LE(bullet->dynamic_steps() - dynamic, 10U);
    EXPECT_TRUE(rig.cell.truth().world_T_object.isApprox(rest, 1e-12));
  }
}

// Friction holds the book (Bullet multiplies the pads' 1.0 by the book's μ): a 1 kg book of
// μ 0.1 squeezed with 20 N (2 × 0.1 × 20 = 4 N < 9.8 N) is not lifted with the hand. (Bullet:
// the pinch cannot carry the book's moment about its edge, so it slides and pivots down.)
TEST_P(SimCellDrivers, AWeakGripOnASlipperyHeavyBookLosesIt) {
  Scenario s = scenario();
  s.motion.waypoints.clear();
  s.object.mass_kg = 1.0;
  s.object.friction = 0.1;
  s.robot.arm_q_rad = grasp_q(s, 0.0);
  CellRig rig(s);
  ASSERT_TRUE(rig.run_until(
      [&] { return rig.ur.phase() == labmm::drivers::ur::UrDriverPhase::kControlling; }, 3000));
  rig.gripper.activate();
  ASSERT_TRUE(
      rig.run_until([&] { return rig.gripper.status().activated && !rig.gripper.busy(); }, 3000));
  ASSERT_TRUE(rig.gripper.close(0.05, 20.0));
  ASSERT_TRUE(rig.run_until([&] { return !rig.gripper.busy(); }, 3000));
  rig.servo_to(grasp_q(s, 0.07), 2.0);
  rig.run(500);
  const auto t = rig.cell.truth();
  EXPECT_LT(t.object_lift_m, 0.05);  // not lifted: a failed grasp by the campaign's measure
  if (GetParam() == PhysicsEngine::kKinematic) {
    EXPECT_FALSE(t.object_between_fingers);  // in Bullet it pivots about the lower finger
  }
}

TEST_P(SimCellDrivers, CameraDeliversFramesAt30HzOfSimTime) {
  CellRig rig(scenario());
  labmm::core::runtime::RgbdFrame f;
  ASSERT_EQ(rig.cell.camera().try_next(f), labmm::core::runtime::FrameStatus::kOk);
  EXPECT_EQ(f.colour.width, 640);
  EXPECT_EQ(f.depth.height, 480);
  EXPECT_EQ(rig.cell.camera().try_next(f), labmm::core::runtime::FrameStatus::kNoFrame);
  int frames = 0;
  std::uint64_t last_seq = f.sequence;
  for (int k = 0; k < 500; ++k) {  // 1 s
    rig.frame();
    if (rig.cell.camera().try_next(f) == labmm::core::runtime::FrameStatus::kOk) {
      ++frames;
      EXPECT_EQ(f.sequence, last_seq + 1);
      last_seq = f.sequence;
    }
  }
  EXPECT_EQ(frames, 30);
}

INSTANTIATE_TEST_SUITE_P(Engines, SimCellDrivers,
                         ::testing::Values(PhysicsEngine::kKinematic, PhysicsEngine::kBullet),
                         [](const ::testing::TestParamInfo<PhysicsEngine>& p) {
                           return p.param == PhysicsEngine::kBullet ? "bullet" : "kinematic";
                         });

}  // namespace
