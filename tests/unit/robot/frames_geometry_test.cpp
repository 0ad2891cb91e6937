// Named frames, whole-body FK, link capsules and the workspace analysis.
#include <gtest/gtest.h>

#include <cmath>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/link_geometry.hpp"
#include "labmm/core/robot/workspace.hpp"

namespace robot = labmm::core::robot;

TEST(Frames, BaseLinkIsAHalfTurnAboutZ) {
  const robot::Pose T = robot::T_dhbase_baselink();
  EXPECT_NEAR((T * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((T * Eigen::Vector3d(0, 0, 1) - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
  EXPECT_TRUE((T * T).isApprox(robot::Pose::Identity()));
  EXPECT_EQ(robot::frame_by_name("base_link"), robot::Frame::kBaseLink);
  EXPECT_EQ(robot::frame_by_name("tool0"), std::nullopt);
}

TEST(Frames, TcpTargetRoundTripsThroughIk) {
  const auto m = robot::ur5e_model();
  const robot::ArmFrames frames;
  robot::Joints q;
  q << 0.2, -1.3, 1.5, -1.4, -1.57, 0.5;
  const robot::Pose T_tcp = robot::fk_frame(m, frames, q, robot::Frame::kTcp);
  EXPECT_NEAR((T_tcp.translation() - robot::fk_flange(m, q).translation()).norm(), 0.15, 1e-12);
  const robot::Pose T_flange = robot::flange_target_for(frames, T_tcp, robot::Frame::kTcp);
  EXPECT_TRUE(T_flange.isApprox(robot::fk_flange(m, q), 1e-12));
  const auto cam = robot::fk_frame(m, frames, q, robot::Frame::kCamera);
  EXPECT_TRUE(robot::flange_target_for(frames, cam, robot::Frame::kCamera)
                  .isApprox(robot::fk_flange(m, q), 1e-12));
}

TEST(Frames, WholeBodyComposesBaseMountAndArm) {
  const auto m = robot::ur5e_model();
  robot::ArmFrames frames;
  robot::BasePose2d base{1.0, 2.0, M_PI / 2.0};
  const robot::Joints q = robot::Joints::Zero();
  const robot::Pose W = robot::fk_world(m, frames, base, q, robot::Frame::kFlange);
  // Arm frame: flange at (a2 + a3, -(d4 + d6), d1 - d5); base turned by 90° and moved.
  const Eigen::Vector3d arm(-0.8172, -0.2329, 0.0628);
  const Eigen::Vector3d expected(1.0 - arm.y(), 2.0 + arm.x(), 0.29 + arm.z());
  EXPECT_LT((W.translation() - expected).norm(), 1e-12);
}

TEST(LinkGeometry, CapsulesFollowTheChain) {
  const auto m = robot::ur5e_model();
  const robot::ArmFrames frames;
  robot::ArmCapsules caps;
  robot::Joints q;
  q << 0.0, -M_PI / 2.0, 0.0, -M_PI / 2.0, 0.0, 0.0;  // arm straight up
  robot::arm_capsules(m, robot::link_geometry_for(m), frames, q, caps);
  // Consecutive capsules touch; the chain ends at the TCP.
  for (int i = 1; i < robot::kCapsuleCount; ++i) {
    EXPECT_LT((caps[static_cast<std::size_t>(i)].p0_m - caps[static_cast<std::size_t>(i - 1)].p1_m)
                  .norm(),
              1e-12)
        << i;
  }
  const auto& upper = caps[static_cast<std::size_t>(robot::CapsuleId::kUpperArm)];
  EXPECT_NEAR((upper.p1_m - upper.p0_m).norm(), 0.425, 1e-12);
  EXPECT_NEAR(upper.radius_m, 0.06, 0.0);
  EXPECT_LT(
      (caps.back().p1_m - robot::fk_frame(m, frames, q, robot::Frame::kTcp).translation()).norm(),
      1e-12);
  // Straight up: the upper arm is vertical, above the shoulder.
  EXPECT_NEAR(upper.p1_m.z() - upper.p0_m.z(), 0.425, 1e-9);
}

TEST(Workspace, VolumeIsDeterministicAndBoundedByTheReachSphere) {
  const auto m = robot::ur5e_model();
  const auto a = robot::reachable_volume(m, 200000, 7, 0.01);
  const auto b = robot::reachable_volume(m, 200000, 7, 0.01);
  EXPECT_EQ(a.volume_fine_m3, b.volume_fine_m3);
  const double sphere = 4.0 / 3.0 * M_PI * std::pow(a.max_reach_m, 3);
  EXPECT_GT(a.max_reach_m, 0.95);
  EXPECT_LT(a.max_reach_m, 0.98);
  // The flange reaches nearly the whole ball around the shoulder.
  EXPECT_GT(a.volume_fine_m3, 0.9 * sphere);
  EXPECT_LT(a.volume_fine_m3, 1.02 * sphere);
  // The wrist centre's set: the ball of radius |a2| + |a3| (and d4 sideways) minus a core.
  const auto w = robot::reachable_volume(m, 200000, 7, 0.01, robot::WorkspacePoint::kWrist);
  const double r_wrist = std::hypot(0.425 + 0.3922, 0.1333);
  EXPECT_NEAR(w.max_reach_m, r_wrist, 2e-3);
  EXPECT_GT(w.volume_fine_m3, 0.85 * 4.0 / 3.0 * M_PI * std::pow(r_wrist, 3));
  EXPECT_LT(w.volume_fine_m3, 1.02 * 4.0 / 3.0 * M_PI * std::pow(r_wrist, 3));
}

TEST(Workspace, ReachabilityMapAgreesWithIk) {
  const auto m = robot::ur5e_model();
  const auto map = robot::reachability_map(m, 1.1, 0.2, 8, 3);
  ASSERT_EQ(map.n, 11);
  // Far corner: nothing; a point 0.5 m out at shoulder height: most orientations.
  EXPECT_EQ(map.at(0, 0, 0), 0.0F);
  EXPECT_GT(map.at(8, 5, 5), 0.5F);
  EXPECT_GT(map.volume_above(0.0F), map.volume_above(0.999F));
}
