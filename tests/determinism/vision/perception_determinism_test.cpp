// Two fresh detector + tracker pipelines over the same seeded render sequence must publish
// bit-identical results (FLANN reseeded, USAC seeded, the plane RANSAC reseeded per frame).
#include <gtest/gtest.h>

#include <cstring>

#include <opencv2/core/utility.hpp>

#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/planar_tracker.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/scene_sampler.hpp"
#include "labmm/test/test_options.hpp"

namespace v = labmm::core::vision;

namespace {

// FNV-1a over the bytes of every published number.
struct Hash {
  std::uint64_t h = 1469598103934665603ULL;
  void add(double x) {
    unsigned char b[sizeof(double)];
    std::memcpy(b, &x, sizeof(x));
    for (const unsigned char c : b) {
      h = (h ^ c) * 1099511628211ULL;
    }
  }
};

std::uint64_t run_once(const v::BenchmarkAssets& assets, std::uint64_t seed) {
  const v::CameraIntrinsics camera;
  v::SamplerConfig cfg;
  cfg.sequence_frames = 6;
  const v::SceneSampler sampler(camera, assets.objects, assets.backgrounds, assets.distractors,
                                cfg);
  v::PlanarDetector detector;
  v::add_benchmark_templates(assets, detector);
  v::PlanarTracker tracker(detector);
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
  v::SeededRng rng(seed);
  Hash hash;
  for (const v::SampledScene& sc : sampler.sample_sequence(rng)) {
    renderer.render(sc.scene, frame);
    const v::TrackUpdate u = tracker.update({frame.colour, frame.depth_mm, 0.001, camera});
    hash.add(u.detection.detected ? 1.0 : 0.0);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        hash.add(u.detection.h(r, c));
        hash.add(u.detection.pose.r(r, c));
      }
      hash.add(u.detection.pose.t_m[r]);
    }
  }
  return hash.h;
}

}  // namespace

TEST(PerceptionDeterminism, SameSeedSameHash) {
  cv::setNumThreads(1);
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << assets.missing;
  const std::uint64_t a = run_once(assets, labmm::test::seed());
  const std::uint64_t b = run_once(assets, labmm::test::seed());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, run_once(assets, labmm::test::seed() + 1));
}
