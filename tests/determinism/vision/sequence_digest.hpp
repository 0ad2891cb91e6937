#pragma once
// What the vision determinism tests compare: one seeded six-frame render sequence of the
// benchmark scenes through a tracker on `detector`, digested (core/runtime's FNV-1a over the bit
// patterns of every published number: detected, inliers, homography, pose).
#include <cstdint>

#include "labmm/core/runtime/fnv1a_hasher.hpp"
#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/planar_tracker.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/scene_sampler.hpp"

namespace labmm::test {

struct SequenceDigest {
  std::uint64_t hash = 0;
  int detected = 0;  // frames with a detection (so a comparison is known to cover some)
};

inline SequenceDigest digest_sequence(const core::vision::BenchmarkAssets& assets,
                                      core::vision::PlanarDetector& detector, std::uint64_t seed) {
  namespace v = core::vision;
  const v::CameraIntrinsics camera;
  v::SamplerConfig cfg;
  cfg.sequence_frames = 6;
  const v::SceneSampler sampler(camera, assets.objects, assets.backgrounds, assets.distractors,
                                cfg);
  v::PlanarTracker tracker(detector);
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
  v::SeededRng rng(seed);
  core::runtime::Fnv1aHasher hash;
  SequenceDigest d;
  for (const v::SampledScene& sc : sampler.sample_sequence(rng)) {
    renderer.render(sc.scene, frame);
    const v::TrackUpdate u = tracker.update({frame.colour, frame.depth_mm, 0.001, camera});
    d.detected += u.detection.detected ? 1 : 0;
    hash.add(u.detection.detected);
    hash.add(static_cast<std::uint64_t>(u.detection.inliers));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        hash.add(u.detection.h(r, c));
        hash.add(u.detection.pose.r(r, c));
      }
      hash.add(u.detection.pose.t_m[r]);
    }
  }
  d.hash = hash.value();
  return d;
}

}  // namespace labmm::test
