// The tracker's bounded search: detect_region() finds an object inside a region at up to full
// resolution with whole-frame coordinates, finds nothing in a region that does not hold it,
// and the pruned template index still detects the closest and the farthest covers. `--cases N`
// sets the number of renders.
#include <gtest/gtest.h>

#include <algorithm>

#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/planar_detector.hpp"
#include "labmm/core/vision/planar_tracker.hpp"
#include "labmm/core/vision/quad_gate.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/scene_sampler.hpp"
#include "labmm/test/test_options.hpp"

namespace v = labmm::core::vision;

namespace {

cv::Rect bounds(const std::array<cv::Point2d, 4>& q) {
  const cv::Rect2d b = v::quad_bounds(q);
  return {static_cast<int>(b.x), static_cast<int>(b.y), static_cast<int>(b.width) + 1,
          static_cast<int>(b.height) + 1};
}

}  // namespace

TEST(RegionSearch, FindsTheObjectInItsRegionAndNothingElsewhere) {
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << assets.missing;
  const v::CameraIntrinsics camera;
  v::SamplerConfig cfg;
  cfg.absent_fraction = 0.0;
  cfg.occlusion_probability = 0.0;
  cfg.max_distractors = 0;
  cfg.min_distance_m = 0.6;  // small enough that a region without it exists
  const v::SceneSampler sampler(camera, assets.objects, assets.backgrounds, assets.distractors,
                                cfg);
  v::PlanarDetector det;
  v::add_benchmark_templates(assets, det);
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
  v::SeededRng rng(labmm::test::seed());
  const auto n = labmm::test::case_count(4);
  for (std::uint64_t c = 0; c < n; ++c) {
    const v::SampledScene sc = sampler.sample_frame(rng);
    renderer.render(sc.scene, frame);
    const v::FrameView view{frame.colour, frame.depth_mm, 0.001, camera};
    const auto& tpl = det.template_at(sc.truth.object_index);
    std::array<cv::Point2d, 4> gt{};
    ASSERT_TRUE(v::project_corners(sc.truth.h, tpl.width_px(), tpl.height_px(), gt));
    const cv::Rect box = bounds(gt);
    const int m = std::max(box.width, box.height) / 3 + 16;
    const cv::Rect region(box.x - m, box.y - m, box.width + 2 * m, box.height + 2 * m);
    const v::Detection in = det.detect_region(view, region, 1.0);
    ASSERT_TRUE(in.detected) << "case " << c << ": " << v::to_string(in.gate);
    EXPECT_EQ(in.template_index, sc.truth.object_index);
    EXPECT_LE(v::worst_corner_distance(in.corners, gt), 2.0)
        << "case " << c << ": corners in whole-frame pixels";
    // The widest strip of the frame beside the object's box, clear of it by 8 px.
    const cv::Rect strips[] = {
        {0, 0, std::max(0, box.x - 8), frame.colour.rows},
        {box.x + box.width + 8, 0, std::max(0, frame.colour.cols - box.x - box.width - 8),
         frame.colour.rows},
        {0, 0, frame.colour.cols, std::max(0, box.y - 8)},
        {0, box.y + box.height + 8, frame.colour.cols,
         std::max(0, frame.colour.rows - box.y - box.height - 8)}};
    const cv::Rect* widest = &strips[0];
    for (const auto& s : strips) {
      widest = s.area() > widest->area() ? &s : widest;
    }
    ASSERT_GT(widest->area(), 0);
    EXPECT_FALSE(det.detect_region(view, *widest, 1.0).detected)
        << "case " << c << ": detected where the object is not";
  }
}

TEST(RegionSearch, PrunedTemplatesFindTheNearestAndTheFarthestCovers) {
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << assets.missing;
  const v::CameraIntrinsics camera;
  v::PlanarDetector det;  // default: features too fine to be seen are dropped
  v::add_benchmark_templates(assets, det);
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
  v::SeededRng rng(labmm::test::seed() + 3);
  for (const double distance : {0.3, 1.0}) {
    v::SamplerConfig cfg;
    cfg.absent_fraction = 0.0;
    cfg.occlusion_probability = 0.0;
    cfg.min_distance_m = distance;
    cfg.max_distance_m = distance + 0.02;
    const v::SceneSampler sampler(camera, assets.objects, assets.backgrounds, assets.distractors,
                                  cfg);
    for (std::uint64_t c = 0; c < labmm::test::case_count(4); ++c) {
      const v::SampledScene sc = sampler.sample_frame(rng);
      renderer.render(sc.scene, frame);
      const v::Detection d = det.detect({frame.colour, frame.depth_mm, 0.001, camera});
      ASSERT_TRUE(d.detected) << distance << " m, case " << c << ": " << v::to_string(d.gate);
      EXPECT_EQ(d.template_index, sc.truth.object_index);
      ASSERT_TRUE(d.has_pose);
      EXPECT_LE(cv::norm(d.pose.t_m - sc.truth.t_m), 0.006) << distance << " m, case " << c;
    }
  }
}
