// The wrist camera's frames and their ground truth: looking straight down at the resting book,
// the cover fills its projected area (visible fraction ~1) and depth reads the distance; an
// occluding sheet hides the part of the cover it covers in perspective; close up, the fingers
// stand in front of the cover (occluded_by_gripper).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cell_rig.hpp"

namespace {

namespace sw = labmm::drivers::sim::world;

// Joints that put the camera `height_m` above the cover's centre, looking straight down, the
// image's x along the book's x.
std::array<double, 6> look_down(const sw::Scenario& s, double height_m) {
  const sw::CellGeometry g(s);
  const Eigen::Isometry3d cover = g.scripted_object_pose(0.0);
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
  world_T_camera.linear().col(0) = cover.linear().col(0);
  world_T_camera.linear().col(1) = -cover.linear().col(1);
  world_T_camera.linear().col(2) = -cover.linear().col(2);
  world_T_camera.translation() = cover.translation() + Eigen::Vector3d(0.0, 0.0, height_m);
  const Eigen::Isometry3d arm_T_flange =
      g.base_T_arm().inverse() * world_T_camera * g.flange_T_camera().inverse();
  std::array<double, 6> q{};
  EXPECT_TRUE(labmm::test::nearest_ik(arm_T_flange, s.robot.arm_q_rad, q));
  return q;
}

sw::Scenario still_scene() {
  sw::Scenario s;
  s.motion.waypoints.clear();
  s.physics.engine = sw::PhysicsEngine::kKinematic;
  return s;
}

TEST(CameraTruth, TheWholeCoverIsVisibleFromAbove) {
  sw::Scenario s = still_scene();
  s.robot.arm_q_rad = look_down(s, 0.45);
  sw::SimCell cell(s, 3);
  const auto t = cell.truth();
  // At 0.45 m the fingertips just graze the cover's near edge at the image's bottom.
  EXPECT_GT(t.visible_fraction, 0.97);
  EXPECT_LE(t.visible_fraction, 1.0);
  EXPECT_NEAR(t.camera_T_object.translation().z(), 0.45, 1e-9);
  EXPECT_NEAR(t.camera_T_object.translation().x(), 0.0, 1e-9);
  // Depth at the image centre: the distance, within the D435 model's noise (sigma ~0.8 mm).
  labmm::core::runtime::RgbdFrame f;
  ASSERT_EQ(cell.camera().try_next(f), labmm::core::runtime::FrameStatus::kOk);
  double sum_mm = 0.0;
  int n = 0;
  for (int v = 230; v < 250; ++v) {
    for (int u = 310; u < 330; ++u) {
      const std::uint16_t d = f.depth.data[v * f.depth.stride_bytes / 2 + u];
      if (d > 0) {
        sum_mm += d;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 300);
  EXPECT_NEAR(sum_mm / n, 450.0, 1.0);
}

TEST(CameraTruth, AnOccludingSheetHidesItsShareInPerspective) {
  sw::Scenario s = still_scene();
  s.robot.arm_q_rad = look_down(s, 0.45);
  s.occluder.start_s = 0.0;
  s.occluder.end_s = 100.0;
  s.occluder.fraction = 0.3;
  s.occluder.height_above_m = 0.06;
  sw::SimCell cell(s, 3);
  // The sheet's edge, 0.048 m left of the cover's centre and 0.06 m above it, seen from 0.45 m,
  // lands 0.048 · 0.45 / 0.39 = 0.0554 m left: 0.12 - 0.0554 = 0.0646 m of 0.24 m hidden.
  EXPECT_NEAR(cell.truth().visible_fraction, 1.0 - 0.0646 / 0.24, 0.02);
}

TEST(CameraTruth, CloseUpTheFingersStandInFrontOfTheCover) {
  sw::Scenario s = still_scene();
  s.robot.arm_q_rad = look_down(s, 0.20);
  sw::SimCell cell(s, 3);
  const auto t = cell.truth();
  EXPECT_TRUE(t.occluded_by_gripper);
  EXPECT_LT(t.visible_fraction, 0.95);
  EXPECT_GT(t.visible_fraction, 0.2);
}

}  // namespace

namespace {

// The default scene's start pose sees the book (the mission's search starts from a view of it).
TEST(CameraTruth, TheDefaultStartPoseSeesTheBook) {
  sw::SimCell cell(sw::Scenario{}, 1);
  const auto t = cell.truth();
  std::printf("default start: visible %.3f camera_T_object t = %.3f %.3f %.3f\n",
              t.visible_fraction, t.camera_T_object.translation().x(),
              t.camera_T_object.translation().y(), t.camera_T_object.translation().z());
  EXPECT_GT(t.visible_fraction, 0.9);
}

}  // namespace
