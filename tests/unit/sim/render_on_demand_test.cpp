// The wrist camera renders on demand (INTERFACES.md §1): a frame read late, after later captures
// were skipped, is bit-identical to the same frame read at once; a frame nobody reads is never
// rendered; and the ground truth (visible fraction, fingers in front) comes from the capture's
// geometry yet equals what the rendered id image shows.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "labmm/drivers/sim/world/cell_geometry.hpp"
#include "labmm/drivers/sim/world/scenario.hpp"
#include "labmm/drivers/sim/world/sim_cell.hpp"
#include "labmm/drivers/sim/world/visibility_truth.hpp"
#include "labmm/drivers/sim/world/wrist_camera.hpp"
#include "labmm/test/test_options.hpp"
#include "look_at.hpp"

namespace sw = labmm::drivers::sim::world;
namespace rt = labmm::core::runtime;

namespace {

using labmm::test::sim::look_at;

// A random view of the book from 0.15–0.75 m, the fingers 12 cm ahead of the camera (so close
// views have them in front of the cover).
sw::WristCamera::Pose random_pose(const sw::Scenario& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  sw::WristCamera::Pose p;
  p.world_T_object = Eigen::Isometry3d::Identity();
  p.world_T_object.linear() =
      Eigen::AngleAxisd(s.object.yaw_rad + 0.5 * u(rng), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  p.world_T_object.translation() =
      Eigen::Vector3d(s.object.x_m + 0.05 * u(rng), s.object.y_m + 0.05 * u(rng),
                      s.table.height_m + s.object.thickness_m);
  const Eigen::Vector3d target =
      p.world_T_object.translation() + Eigen::Vector3d(0.08 * u(rng), 0.08 * u(rng), 0.0);
  const Eigen::Vector3d eye =
      target + Eigen::Vector3d(0.2 * u(rng) - 0.05, 0.2 * u(rng), 0.45 + 0.3 * u(rng));
  p.world_T_camera = look_at(eye, target, 0.4 * u(rng));
  p.world_T_tcp = p.world_T_camera;
  p.world_T_tcp.translation() += p.world_T_camera.linear() * Eigen::Vector3d(0.0, 0.03, 0.12);
  p.finger_opening_m = 0.02 + 0.015 * (u(rng) + 1.0);
  p.t_s = 0.0;
  return p;
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) {
    return false;
  }
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), static_cast<std::size_t>(a.cols) * a.elemSize()) != 0) {
      return false;
    }
  }
  return true;
}

}  // namespace

TEST(RenderOnDemand, AFrameReadLateIsTheSameFrameAsOneReadAtOnce) {
  const sw::Scenario s;  // the default camera model: noise, dropout, blur, vignetting
  const sw::CellGeometry g(s);
  std::mt19937_64 rng(labmm::test::seed());
  const std::uint64_t cases = labmm::test::case_count(3);
  for (std::uint64_t c = 0; c < cases; ++c) {
    std::vector<sw::WristCamera::Pose> poses;
    for (int i = 0; i < 4; ++i) {
      poses.push_back(random_pose(s, rng));
    }
    sw::WristCamera eager(s, g, 11);  // reads every frame
    sw::WristCamera lazy(s, g, 11);   // reads only the last
    rt::RgbdFrame fe;
    rt::RgbdFrame fl;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      eager.capture(poses[i], static_cast<std::int64_t>(i) * 33'000'000);
      ASSERT_EQ(eager.source().try_next(fe), rt::FrameStatus::kOk);
      lazy.capture(poses[i], static_cast<std::int64_t>(i) * 33'000'000);
      EXPECT_EQ(lazy.visible_fraction(), eager.visible_fraction());
      EXPECT_EQ(lazy.occluded_by_gripper(), eager.occluded_by_gripper());
    }
    EXPECT_EQ(lazy.source().renders(), 0U);  // captured four, read none: nothing rendered
    ASSERT_EQ(lazy.source().try_next(fl), rt::FrameStatus::kOk);
    EXPECT_EQ(lazy.source().try_next(fl), rt::FrameStatus::kNoFrame);  // handed out once
    EXPECT_EQ(eager.source().renders(), 4U);
    EXPECT_EQ(lazy.source().renders(), 1U);
    EXPECT_EQ(fl.stamp_ns, fe.stamp_ns);
    EXPECT_EQ(fl.sequence, fe.sequence);
    EXPECT_TRUE(same_bytes(lazy.source().last().colour, eager.source().last().colour));
    EXPECT_TRUE(same_bytes(lazy.source().last().depth_mm, eager.source().last().depth_mm));
    EXPECT_TRUE(same_bytes(lazy.source().last().id, eager.source().last().id));
    // And the frames differ from one capture to the next (noise seeds, poses): a camera that
    // always returned the same image would pass the comparison above.
    sw::WristCamera first(s, g, 11);
    first.capture(poses[0], 0);
    EXPECT_FALSE(same_bytes(first.source().render_latest().colour, lazy.source().last().colour));
  }
}

TEST(RenderOnDemand, FramesNobodyReadsAreNotRendered) {
  sw::Scenario s;
  s.physics.engine = sw::PhysicsEngine::kKinematic;
  sw::SimCell cell(s, 5);
  cell.step_to(1'000'000'000);
  EXPECT_GE(cell.frames_rendered(), 30U);  // due and captured (30 Hz)
  EXPECT_EQ(cell.camera_renders(), 0U);
  const std::uint64_t before = cell.state_hash();  // hashing renders nothing either
  EXPECT_EQ(cell.camera_renders(), 0U);
  rt::RgbdFrame f;
  ASSERT_EQ(cell.camera().try_next(f), rt::FrameStatus::kOk);
  EXPECT_EQ(cell.camera_renders(), 1U);
  EXPECT_GT(f.stamp_ns, 950'000'000);    // the newest capture, not the first
  EXPECT_EQ(cell.state_hash(), before);  // reading a frame does not change the world
}

TEST(RenderOnDemand, TheGeometricTruthEqualsTheRenderedIds) {
  const sw::Scenario s;
  const sw::CellGeometry g(s);
  sw::WristCamera cam(s, g, 3);
  std::mt19937_64 rng(labmm::test::seed() + 1);
  const std::uint64_t cases = labmm::test::case_count(12);
  int hidden_cases = 0;
  int seen_cases = 0;
  for (std::uint64_t c = 0; c < cases; ++c) {
    cam.capture(random_pose(s, rng), 0);
    const cv::Mat& id = cam.source().render_latest().id;
    const int rendered_px = cv::countNonZero(id == sw::WristCamera::kObjectId);
    sw::VisibilityTruth truth;
    // The cover is the plane with the object's id.
    std::size_t cover = 0;
    while (cam.source().view().planes[cover].id != sw::WristCamera::kObjectId) {
      ++cover;
    }
    const sw::Visibility v = truth.measure(cam.source().view(), cover, sw::WristCamera::kFingerId);
    // Finger pixels of the rendered image whose ray meets the cover's rectangle (the rule the
    // truth used when it read the rendered image).
    const labmm::core::vision::TexturedPlane& pl = cam.source().view().planes[cover];
    const cv::Vec3d n(pl.r(0, 2), pl.r(1, 2), pl.r(2, 2));
    const double nt = n.dot(pl.t_m);
    const auto& k = s.camera;
    bool finger_in_front = false;
    for (int y = 0; y < id.rows && !finger_in_front; ++y) {
      for (int x = 0; x < id.cols; ++x) {
        if (id.at<std::uint16_t>(y, x) != sw::WristCamera::kFingerId) {
          continue;
        }
        const cv::Vec3d ray((x - k.cx_px) / k.fx_px, (y - k.cy_px) / k.fy_px, 1.0);
        const double den = n.dot(ray);
        if (std::abs(den) > 1e-12 && nt / den > 0.0) {
          const cv::Vec3d local = pl.r.t() * (ray * (nt / den) - pl.t_m);
          // Half a pixel's worth inside the edges: the rule and the raster may split an edge
          // pixel differently.
          if (std::abs(local[0]) < pl.width_m * 0.5 - 1e-3 &&
              std::abs(local[1]) < pl.height_m * 0.5 - 1e-3) {
            finger_in_front = true;
            break;
          }
        }
      }
    }
    std::printf("case %llu: cover %d px rendered, %lld from geometry; fingers in front %d / %d\n",
                static_cast<unsigned long long>(c), rendered_px,
                static_cast<long long>(v.target_px), finger_in_front ? 1 : 0,
                v.hidden_by_id ? 1 : 0);
    EXPECT_EQ(v.target_px, rendered_px) << "case " << c;
    if (finger_in_front) {
      EXPECT_TRUE(v.hidden_by_id) << "case " << c;
    }
    EXPECT_EQ(v.hidden_by_id, cam.occluded_by_gripper());
    EXPECT_EQ(cam.visible_fraction() > 0.0, v.target_px > 0);
    hidden_cases += v.hidden_by_id ? 1 : 0;
    seen_cases += v.target_px > 1000 ? 1 : 0;
  }
  // The views must exercise both answers (a test of views that see nothing proves nothing).
  if (cases >= 12) {
    EXPECT_GT(hidden_cases, 0);
    EXPECT_LT(hidden_cases, static_cast<int>(cases));
    EXPECT_GT(seen_cases, static_cast<int>(cases) / 2);
  }
}
