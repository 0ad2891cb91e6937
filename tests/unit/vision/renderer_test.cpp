// The synthetic RGB-D renderer: exact geometry (H = K [r1 r2 t] A, Z = r3·t / r3·K⁻¹[u v 1]),
// the D435-like depth model's statistics, exact occlusion and byte-for-byte determinism.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>

#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/scene_sampler.hpp"
#include "labmm/core/vision/synthetic_camera.hpp"
#include "labmm/test/test_options.hpp"

namespace v = labmm::core::vision;

namespace {

cv::Mat checker(int w, int h) {
  cv::Mat t(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool c = ((x / 16) + (y / 16)) % 2 == 0;
      t.at<cv::Vec3b>(y, x) = c ? cv::Vec3b(230, 200, 40) : cv::Vec3b(20, 60, 120);
    }
  }
  return t;
}

v::RenderScene tilted_plane_scene() {
  v::RenderScene s;
  v::TexturedPlane p;
  p.texture = checker(320, 240);
  p.width_m = 0.24;
  p.height_m = 0.18;
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(0.4, -0.3, 0.2), r);
  // Facing the camera (object z toward −z_cam), then tilted.
  p.r = r * cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  p.t_m = {0.02, -0.01, 0.6};
  p.id = 1;
  s.planes.push_back(p);
  return s;
}

}  // namespace

TEST(RgbdRenderer, ExactDepthAndHomographyOfAPlane) {
  const v::RenderScene s = tilted_plane_scene();
  v::RgbdRenderer r;
  v::RenderedFrame f;
  r.render(s, f);
  const v::TexturedPlane& p = s.planes[0];
  const cv::Vec3d n(p.r(0, 2), p.r(1, 2), p.r(2, 2));
  const cv::Matx33d kinv = s.camera.k().inv();
  int checked = 0;
  for (int y = 0; y < f.id.rows; y += 7) {
    for (int x = 0; x < f.id.cols; x += 7) {
      if (f.id.at<std::uint16_t>(y, x) != 1) {
        continue;
      }
      const double z = n.dot(p.t_m) / n.dot(kinv * cv::Vec3d(x, y, 1));
      ASSERT_NEAR(f.depth_true_m.at<float>(y, x), z, 1e-5);
      ASSERT_NEAR(f.depth_mm.at<std::uint16_t>(y, x), z * 1000.0, 0.51);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
  // The texture centre lands where the homography says, with the texture's colour.
  const cv::Matx33d h = v::RgbdRenderer::plane_homography(s.camera.k(), p);
  const cv::Vec3d c = h * cv::Vec3d(8, 8, 1);  // centre of the first (yellow) checker square
  const cv::Vec3b px = f.colour.at<cv::Vec3b>(static_cast<int>(std::lround(c[1] / c[2])),
                                              static_cast<int>(std::lround(c[0] / c[2])));
  EXPECT_GT(px[0], 180);
  EXPECT_LT(px[2], 90);
}

TEST(RgbdRenderer, DepthModelMatchesTheD435Figures) {
  v::RenderScene s;
  s.background_normal = {0, 0, -1};
  s.background_d = -1.0;  // a wall at Z = 1 m
  s.depth.noise = true;
  s.depth.dropout = 0.02;
  s.depth.scale_bias = 0.015;
  v::RgbdRenderer r;
  v::RenderedFrame f;
  r.render(s, f);
  double sum = 0.0;
  double sq = 0.0;
  int valid = 0;
  for (int y = 0; y < f.depth_mm.rows; ++y) {
    for (int x = 0; x < f.depth_mm.cols; ++x) {
      const int d = f.depth_mm.at<std::uint16_t>(y, x);
      if (d == 0) {
        continue;
      }
      const double e = d - 1015.0;
      sum += e;
      sq += e * e;
      ++valid;
    }
  }
  const double total = f.depth_mm.total();
  EXPECT_NEAR(1.0 - valid / total, 0.02, 0.003);
  EXPECT_NEAR(sum / valid, 0.0, 0.1);
  // σ_Z = Z²·0.08 / (424 px · 0.05 m) at Z = 1.015 m: 3.89 mm (plus ±0.29 mm of rounding).
  EXPECT_NEAR(std::sqrt(sq / valid), 3.90, 0.15);
}

TEST(RgbdRenderer, SameSceneSameBytesOtherSeedOtherNoise) {
  v::RenderScene s = tilted_plane_scene();
  s.photometric.read_noise_dn = 2.0;
  s.photometric.jpeg_quality = 80;
  s.depth.noise = true;
  s.depth.dropout = 0.01;
  s.depth.edge_band_px = 3;
  s.noise_seed = labmm::test::seed();
  v::RgbdRenderer r;
  v::RenderedFrame a;
  v::RenderedFrame b;
  r.render(s, a);
  r.render(s, b);
  EXPECT_EQ(cv::norm(a.colour, b.colour, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth_mm, b.depth_mm, cv::NORM_INF), 0.0);
  s.noise_seed += 1;
  r.render(s, b);
  EXPECT_GT(cv::norm(a.colour, b.colour, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a.depth_mm, b.depth_mm, cv::NORM_L1), 0.0);
}

TEST(SceneSampler, SeededScenesRepeatAndOcclusionIsExact) {
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << "opencv-doc image missing: " << assets.missing;
  const v::CameraIntrinsics cam;
  v::SamplerConfig cfg;
  cfg.occlusion_probability = 1.0;
  cfg.absent_fraction = 0.0;
  const v::SceneSampler sampler(cam, assets.objects, assets.backgrounds, assets.distractors, cfg);
  v::SeededRng r1(labmm::test::seed());
  v::SeededRng r2(labmm::test::seed());
  v::RgbdRenderer renderer;
  v::RenderedFrame with;
  v::RenderedFrame without;
  const auto n = labmm::test::case_count(4);
  for (std::uint64_t i = 0; i < n; ++i) {
    v::SampledScene a = sampler.sample_frame(r1);
    const v::SampledScene b = sampler.sample_frame(r2);
    ASSERT_TRUE(a.truth.present);
    EXPECT_EQ(cv::norm(a.truth.t_m - b.truth.t_m), 0.0);
    EXPECT_EQ(a.scene.noise_seed, b.scene.noise_seed);
    ASSERT_GT(a.truth.occluded_fraction, 0.09);
    a.scene.photometric = {};
    a.scene.depth = {};
    renderer.render(a.scene, with);
    a.scene.planes.pop_back();  // the occluder is the last plane
    renderer.render(a.scene, without);
    const double visible = cv::countNonZero(with.id == 1);
    const double full = cv::countNonZero(without.id == 1);
    // The strip covers `fraction` of the cover's area; perspective changes the pixel share a
    // little.
    EXPECT_NEAR(1.0 - visible / full, a.truth.occluded_fraction, 0.06);
  }
}

TEST(SyntheticCamera, RendersTheWorldFromTheCameraPoseThroughTheHal) {
  // The plane of tilted_plane_scene() in the camera frame, put into a world where the camera
  // sits at (0.1, 0.2, 0.3) turned by 0.2 rad about z: the view must be the same image.
  const v::RenderScene in_camera = tilted_plane_scene();
  cv::Matx33d world_r_cam;
  cv::Rodrigues(cv::Vec3d(0, 0, 0.2), world_r_cam);
  const cv::Vec3d world_t_cam(0.1, 0.2, 0.3);
  v::RenderScene world = in_camera;
  world.planes[0].r = world_r_cam * in_camera.planes[0].r;
  world.planes[0].t_m = world_r_cam * in_camera.planes[0].t_m + world_t_cam;
  world.background_normal = world_r_cam * in_camera.background_normal;
  world.background_d = in_camera.background_d + world.background_normal.dot(world_t_cam);
  v::SyntheticCamera camera(world);
  labmm::core::runtime::RgbdFrame frame;
  EXPECT_EQ(camera.try_next(frame), labmm::core::runtime::FrameStatus::kNoFrame);
  camera.capture(world_r_cam, world_t_cam, 123);
  ASSERT_EQ(camera.try_next(frame), labmm::core::runtime::FrameStatus::kOk);
  EXPECT_EQ(frame.stamp_ns, 123);
  EXPECT_EQ(frame.sequence, 1U);
  EXPECT_EQ(camera.try_next(frame), labmm::core::runtime::FrameStatus::kNoFrame);
  v::RgbdRenderer r;
  v::RenderedFrame direct;
  r.render(in_camera, direct);
  EXPECT_LE(cv::norm(direct.colour, camera.last().colour, cv::NORM_INF), 1.0);
  EXPECT_LE(cv::norm(direct.depth_mm, camera.last().depth_mm, cv::NORM_INF), 1.0);
  ASSERT_EQ(frame.colour.width, 640);
  EXPECT_EQ(frame.colour.data, camera.last().colour.data);
  EXPECT_NEAR(frame.intrinsics.fx_px, 615.0, 1e-12);
}
