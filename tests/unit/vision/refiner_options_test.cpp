// The refiner's cost savings (RefineOptions) must not change what it measures. On seeded renders
// (the benchmark's sampler: clutter, distractors, noise, occluders), each refinement starts from
// the true homography shifted by a few pixels, as a tracker's prediction is, and runs with
// main's options and with the defaults:
// - the box-only warp and the fused contrast pass compute the same image and statistics, so
//   with the same fit they give the same homography (to float rounding) and the same points;
// - the compact fit (own RANSAC + least squares) lands as close to the truth as
//   cv::findHomography did: within 0.05 px of it on unoccluded frames, and no worse on the
//   median over all frames.
// `--cases N` sets the renders.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/homography_refiner.hpp"
#include "labmm/core/vision/planar_detector.hpp"
#include "labmm/core/vision/quad_gate.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/scene_sampler.hpp"
#include "labmm/test/test_options.hpp"

namespace v = labmm::core::vision;

namespace {

double worst_corner(const cv::Matx33d& a, const cv::Matx33d& b, const v::PlanarTemplate& tpl) {
  std::array<cv::Point2d, 4> qa{};
  std::array<cv::Point2d, 4> qb{};
  if (!v::project_corners(a, tpl.width_px(), tpl.height_px(), qa) ||
      !v::project_corners(b, tpl.width_px(), tpl.height_px(), qb)) {
    return 1e9;
  }
  return v::worst_corner_distance(qa, qb);
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x.empty() ? 0.0 : x[x.size() / 2];
}

}  // namespace

TEST(RefinerOptions, SavingsMeasureWhatMainMeasured) {
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << assets.missing;
  const v::CameraIntrinsics camera;
  v::SamplerConfig cfg;
  cfg.absent_fraction = 0.0;
  const v::SceneSampler sampler(camera, assets.objects, assets.backgrounds, assets.distractors,
                                cfg);
  v::PlanarDetector det;
  v::add_benchmark_templates(assets, det);
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
  v::SeededRng rng(labmm::test::seed());
  v::RefineOptions image_only = v::RefineOptions::legacy();
  image_only.warp_cover_only = true;
  image_only.fused_contrast = true;
  std::vector<double> err_main;
  std::vector<double> err_new;
  int compared = 0;
  const auto n = labmm::test::case_count(8);
  for (std::uint64_t c = 0; c < n; ++c) {
    const v::SampledScene sc = sampler.sample_frame(rng);
    ASSERT_TRUE(sc.truth.present);
    renderer.render(sc.scene, frame);
    cv::Mat grey;
    cv::cvtColor(frame.colour, grey, cv::COLOR_BGR2GRAY);
    const v::PlanarTemplate& tpl = det.template_at(sc.truth.object_index);
    v::HomographyRefiner& refiner = det.refiner(sc.truth.object_index);
    // A prediction off by a few pixels, as a tracked frame's is.
    const cv::Matx33d shift(1, 0, rng.uniform(-4.0, 4.0), 0, 1, rng.uniform(-4.0, 4.0), 0, 0, 1);
    const cv::Matx33d start = shift * sc.truth.h;

    refiner.set_options(v::RefineOptions::legacy());
    const v::RefineResult a = refiner.refine(grey, start, 2, 1, true);
    refiner.set_options(image_only);
    const v::RefineResult b = refiner.refine(grey, start, 2, 1, true);
    refiner.set_options(v::RefineOptions{});
    const v::RefineResult d = refiner.refine(grey, start, 2, 1, true);
    // The colour frame, converted by the refiner over its region only: the same pixels.
    const v::RefineResult e = refiner.refine(frame.colour, start, 2, 1, true);
    ASSERT_EQ(a.ok, b.ok) << "case " << c;
    ASSERT_EQ(a.ok, d.ok) << "case " << c;
    ASSERT_EQ(d.ok, e.ok) << "case " << c;
    if (!a.ok) {
      continue;  // an occluder over most of the cover: nothing to compare
    }
    ++compared;
    EXPECT_LT(worst_corner(a.h, b.h, tpl), 1e-3) << "case " << c;
    EXPECT_NEAR(a.confirmed, b.confirmed, 1) << "case " << c;
    EXPECT_NEAR(a.ncc, b.ncc, 1e-3) << "case " << c;
    EXPECT_EQ(worst_corner(d.h, e.h, tpl), 0.0) << "case " << c;
    EXPECT_EQ(d.confirmed, e.confirmed) << "case " << c;
    // Unoccluded, both RANSACs keep the same points and the fits agree. With an occluder (and
    // no depth mask here) the points LK pulled part way sit near the 1.5 px threshold, which of
    // them the two differently seeded RANSACs keep moves the extrapolated corners either way
    // (up to 1 px at 30 % hidden), and only the median error below compares.
    if (sc.truth.occluded_fraction == 0.0) {
      EXPECT_LT(worst_corner(a.h, d.h, tpl), 0.05) << "case " << c;
      EXPECT_NEAR(a.confirmed, d.confirmed, std::max(2.0, 0.03 * a.tried)) << "case " << c;
    }
    err_main.push_back(worst_corner(a.h, sc.truth.h, tpl));
    err_new.push_back(worst_corner(d.h, sc.truth.h, tpl));
  }
  ASSERT_GE(compared, static_cast<int>(n) / 2);
  EXPECT_LE(median(err_new), median(err_main) + 0.02);
  std::printf("refiner options: %d frames, worst-corner error median %.4f px (main %.4f px)\n",
              compared, median(err_new), median(err_main));
}
