// Tracking a moving object through seeded render sequences: smooth 6-DoF motion, an occlusion
// of 10–30 % by a closer patch, and five frames with the object out of view. The tracker must
// follow (no full detection on most frames), stay within the source's 6 mm, report the loss and
// re-acquire. `--cases N` sets the number of sequences.
#include <gtest/gtest.h>

#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/planar_tracker.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/scene_sampler.hpp"
#include "labmm/test/test_options.hpp"

namespace v = labmm::core::vision;

namespace {

v::SamplerConfig sequence_config() {
  v::SamplerConfig cfg;
  cfg.sequence_frames = 45;
  return cfg;
}

// The benchmark's photos, a sampler of 45-frame sequences and a detector with every object.
class Tracking : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(assets.ok()) << assets.missing;
    v::add_benchmark_templates(assets, detector);
  }
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  const v::CameraIntrinsics camera;
  const v::SceneSampler sampler{camera, assets.objects, assets.backgrounds, assets.distractors,
                                sequence_config()};
  v::PlanarDetector detector;
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
};

}  // namespace

TEST_F(Tracking, FollowsThroughOcclusionLosesAndReacquires) {
  v::PlanarTracker tracker(detector);
  v::SeededRng rng(labmm::test::seed());
  const auto sequences = labmm::test::case_count(2);
  for (std::uint64_t q = 0; q < sequences; ++q) {
    const std::vector<v::SampledScene> seq = sampler.sample_sequence(rng);
    ASSERT_EQ(seq.size(), 45U);
    tracker.reset();
    int present = 0;
    int within_6mm = 0;
    int tracked = 0;
    int occluded = 0;
    int occluded_ok = 0;
    bool was_absent = false;
    int frames_to_reacquire = -1;
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const v::SampledScene& sc = seq[k];
      renderer.render(sc.scene, frame);
      const v::FrameView view{frame.colour, frame.depth_mm, 0.001, camera};
      const v::TrackUpdate u = tracker.update(view);
      if (!sc.truth.present) {
        EXPECT_FALSE(u.detection.detected)
            << "sequence " << q << " frame " << k << ": absent object reported";
        EXPECT_NE(u.state, v::TrackState::kTracking);
        was_absent = true;
        frames_to_reacquire = 0;
        continue;
      }
      ++present;
      const bool ok = u.detection.detected && u.detection.has_pose &&
                      cv::norm(u.detection.pose.t_m - sc.truth.t_m) <= 0.006;
      within_6mm += ok ? 1 : 0;
      tracked += (u.state == v::TrackState::kTracking && !u.redetected) ? 1 : 0;
      if (sc.truth.occluded_fraction > 0.0) {
        ++occluded;
        occluded_ok += ok ? 1 : 0;
      }
      if (was_absent && frames_to_reacquire >= 0) {
        if (ok) {
          was_absent = false;
        } else {
          ++frames_to_reacquire;
        }
      }
    }
    EXPECT_GE(within_6mm, present - 1) << "sequence " << q;
    EXPECT_GE(tracked, present * 8 / 10) << "most frames should be tracked, not re-detected";
    EXPECT_GT(occluded, 0);
    EXPECT_GE(occluded_ok, occluded - 1);
    EXPECT_FALSE(was_absent) << "not re-acquired after the object came back";
    EXPECT_LE(frames_to_reacquire, 1);
  }
}

// The sliced search (issue 4's p99): after a loss no attempt runs SIFT on more than
// search_budget_fraction of the pixels of a whole-frame detection, only the track's first
// attempt takes the whole frame, and the object is still re-acquired at once. The same frames
// through main's whole-frame turns (fraction 1) show what the slicing removes.
TEST_F(Tracking, SearchAfterALossNeverTakesTheWholeFrame) {
  v::PlanarTracker sliced(detector);
  v::TrackerConfig whole_config;
  whole_config.search_budget_fraction = 1.0;
  v::PlanarTracker whole(detector, whole_config);
  const double s0 = detector.config().detect_scale;
  const double frame_px = static_cast<double>(camera.width_px * camera.height_px) * s0 * s0;
  const double fraction = v::TrackerConfig{}.search_budget_fraction;
  ASSERT_LT(fraction, 1.0);

  v::SeededRng rng(labmm::test::seed());
  const std::vector<v::SampledScene> seq = sampler.sample_sequence(rng);
  int absent = 0;
  int sliced_attempts = 0;
  double sliced_max = 0.0;
  double whole_max = 0.0;
  bool was_absent = false;
  bool reacquired = false;
  for (std::size_t k = 0; k < seq.size(); ++k) {
    renderer.render(seq[k].scene, frame);
    const v::FrameView view{frame.colour, frame.depth_mm, 0.001, camera};
    const v::TrackUpdate u = sliced.update(view);
    const v::TrackUpdate w = whole.update(view);
    if (k == 0) {
      ASSERT_TRUE(u.redetected);
      EXPECT_LE(u.searched_px, frame_px * 1.001) << "the first attempt: one whole frame";
      EXPECT_TRUE(u.detection.detected);
      continue;
    }
    if (u.redetected) {
      ++sliced_attempts;
      sliced_max = std::max(sliced_max, u.searched_px);
      EXPECT_LE(u.searched_px, fraction * frame_px * 1.01) << "frame " << k;
    }
    if (w.redetected) {
      whole_max = std::max(whole_max, w.searched_px);
    }
    if (!seq[k].truth.present) {
      ++absent;
      was_absent = true;
    } else if (was_absent && !reacquired) {
      reacquired = true;
      EXPECT_TRUE(u.detection.detected) << "not re-acquired in the frame the object came back";
    }
  }
  EXPECT_GE(absent, 5);
  EXPECT_GE(sliced_attempts, absent);
  EXPECT_TRUE(reacquired);
  EXPECT_GT(sliced_max, 0.25 * fraction * frame_px) << "the attempts search something";
  EXPECT_GT(whole_max, 0.95 * frame_px) << "main's turns took whole frames";
}
