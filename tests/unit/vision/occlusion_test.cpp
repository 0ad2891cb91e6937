// Occlusion handling on seeded renders with a closer patch over 10–30 % of the cover: the mask
// that the detector derives from the depth and the cover's plane must cover the occluder and
// leave the rest of the cover usable, and the refinement that leaves the masked pixels out must
// put the corners closer to the truth than the one that does not. `--cases N` sets the renders.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/planar_detector.hpp"
#include "labmm/core/vision/quad_gate.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/scene_sampler.hpp"
#include "labmm/test/test_options.hpp"

namespace v = labmm::core::vision;

namespace {

// The sampler's plane ids (scene_sampler.cpp): the object and its occluder.
constexpr int kObjectId = 1;
constexpr int kOccluderId = 2;

v::SceneSampler occluded_sampler(const v::BenchmarkAssets& a, const v::CameraIntrinsics& k) {
  v::SamplerConfig cfg;
  cfg.absent_fraction = 0.0;
  cfg.occlusion_probability = 1.0;
  return {k, a.objects, a.backgrounds, a.distractors, cfg};
}

double worst_corner_error(const v::Detection& d, const v::SceneTruth& t,
                          const v::PlanarTemplate& tpl) {
  std::array<cv::Point2d, 4> gt{};
  if (!d.detected || !v::project_corners(t.h, tpl.width_px(), tpl.height_px(), gt)) {
    return 1e9;
  }
  return v::worst_corner_distance(d.corners, gt);
}

}  // namespace

TEST(Occlusion, DepthMaskCoversTheOccluderAndSparesTheCover) {
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << assets.missing;
  const v::CameraIntrinsics camera;
  const v::SceneSampler sampler = occluded_sampler(assets, camera);
  v::PlanarDetector det;
  v::add_benchmark_templates(assets, det);
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
  v::SeededRng rng(labmm::test::seed());
  const auto n = labmm::test::case_count(4);
  for (std::uint64_t c = 0; c < n; ++c) {
    const v::SampledScene sc = sampler.sample_frame(rng);
    ASSERT_TRUE(sc.truth.present);
    ASSERT_GT(sc.truth.occluded_fraction, 0.0);
    renderer.render(sc.scene, frame);
    const v::FrameView view{frame.colour, frame.depth_mm, 0.001, camera};
    v::ObjectPose truth;
    truth.r = sc.truth.r;
    truth.t_m = sc.truth.t_m;
    const cv::Mat mask = det.occlusion_mask(view, sc.truth.object_index, sc.truth.h, truth,
                                            1.0 + sc.scene.depth.scale_bias)
                             .clone();
    ASSERT_FALSE(mask.empty()) << "case " << c << ": occluder not found in the depth";
    // Occluder pixels with a depth measurement must be masked; cover pixels further than the
    // growth (9 px) plus the 2×2 sampling from any occluder pixel must not be.
    cv::Mat not_occluder = frame.id != kOccluderId;
    cv::Mat dist;
    cv::distanceTransform(not_occluder, dist, cv::DIST_L2, 3);
    int occ = 0;
    int occ_masked = 0;
    int cover_far = 0;
    int cover_far_masked = 0;
    for (int y = 0; y < mask.rows; ++y) {
      for (int x = 0; x < mask.cols; ++x) {
        const int id = frame.id.at<std::uint16_t>(y, x);
        const bool m = mask.at<unsigned char>(y, x) != 0;
        if (id == kOccluderId && frame.depth_mm.at<std::uint16_t>(y, x) != 0) {
          // Only the part over the cover's quadrilateral is searched.
          const cv::Vec3d p = sc.truth.h.inv() * cv::Vec3d(x, y, 1.0);
          const auto& tpl = det.template_at(sc.truth.object_index);
          const double u = p[0] / p[2];
          const double w = p[1] / p[2];
          if (u > 2 && w > 2 && u < tpl.width_px() - 3 && w < tpl.height_px() - 3) {
            ++occ;
            occ_masked += m ? 1 : 0;
          }
        } else if (id == kObjectId && dist.at<float>(y, x) > 12.0F) {
          ++cover_far;
          cover_far_masked += m ? 1 : 0;
        }
      }
    }
    std::printf("case %llu: occluder %d px, %d masked; far cover %d px, %d masked\n",
                static_cast<unsigned long long>(c), occ, occ_masked, cover_far, cover_far_masked);
    ASSERT_GT(occ, 100) << "case " << c;
    EXPECT_GE(occ_masked, occ * 97 / 100) << "case " << c;
    EXPECT_LE(cover_far_masked, cover_far / 100) << "case " << c;
  }
}

TEST(Occlusion, NoMaskWithoutAnOccluderOrWithoutDepth) {
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << assets.missing;
  const v::CameraIntrinsics camera;
  v::SamplerConfig cfg;
  cfg.absent_fraction = 0.0;
  cfg.occlusion_probability = 0.0;
  const v::SceneSampler sampler(camera, assets.objects, assets.backgrounds, assets.distractors,
                                cfg);
  v::PlanarDetector det;
  v::add_benchmark_templates(assets, det);
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
  v::SeededRng rng(labmm::test::seed() + 7);
  for (std::uint64_t c = 0; c < labmm::test::case_count(4); ++c) {
    const v::SampledScene sc = sampler.sample_frame(rng);
    renderer.render(sc.scene, frame);
    v::ObjectPose truth;
    truth.r = sc.truth.r;
    truth.t_m = sc.truth.t_m;
    const double scale = 1.0 + sc.scene.depth.scale_bias;
    EXPECT_TRUE(det.occlusion_mask({frame.colour, frame.depth_mm, 0.001, camera},
                                   sc.truth.object_index, sc.truth.h, truth, scale)
                    .empty())
        << "case " << c;
    EXPECT_TRUE(det.occlusion_mask({frame.colour, cv::Mat(), 0.001, camera}, sc.truth.object_index,
                                   sc.truth.h, truth, scale)
                    .empty());
  }
}

TEST(Occlusion, MaskedRefinementPutsTheCornersCloser) {
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << assets.missing;
  const v::CameraIntrinsics camera;
  const v::SceneSampler sampler = occluded_sampler(assets, camera);
  v::DetectorConfig off;
  off.depth_occlusion_mask = false;
  off.trim_residuals = false;
  v::PlanarDetector with_mask;
  v::PlanarDetector without(off);
  v::add_benchmark_templates(assets, with_mask);
  v::add_benchmark_templates(assets, without);
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
  v::SeededRng rng(labmm::test::seed() + 1);
  std::vector<double> on_px;
  std::vector<double> off_px;
  const auto n = labmm::test::case_count(6);
  for (std::uint64_t c = 0; c < n; ++c) {
    const v::SampledScene sc = sampler.sample_frame(rng);
    renderer.render(sc.scene, frame);
    const v::FrameView view{frame.colour, frame.depth_mm, 0.001, camera};
    const auto& tpl = with_mask.template_at(sc.truth.object_index);
    on_px.push_back(worst_corner_error(with_mask.detect(view), sc.truth, tpl));
    off_px.push_back(worst_corner_error(without.detect(view), sc.truth, tpl));
  }
  std::sort(on_px.begin(), on_px.end());
  std::sort(off_px.begin(), off_px.end());
  const std::size_t mid = on_px.size() / 2;
  std::printf("median worst-corner error: %.2f px with the mask, %.2f px without\n", on_px[mid],
              off_px[mid]);
  EXPECT_LE(on_px[mid], 1.5) << "median worst-corner error with the mask";
  EXPECT_LE(on_px[mid], off_px[mid]) << "the mask must not make the corners worse";
  // Every occluded cover is still found.
  EXPECT_LT(on_px.back(), 1e8);
}
