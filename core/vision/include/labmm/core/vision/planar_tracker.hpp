#pragma once
// Continuous pose of one detected object, frame to frame (the source updates its pose "until the
// object is no longer visible"). After a detection, each frame predicts the homography (constant
// velocity in the image), refines it directly against the template (HomographyRefiner: drift
// free, sub-pixel), gates the result, and computes the pose. When the gates fail — an occluding
// gripper, the object leaving the view — the same frame falls back to a full detection, which
// re-acquires the object or reports it lost.
#include <cstdint>

#include "labmm/core/vision/detection.hpp"
#include "labmm/core/vision/planar_detector.hpp"

namespace labmm::core::vision {

enum class TrackState : std::uint8_t { kSearching, kTracking, kLost };

struct TrackerConfig {
  int lk_levels = 2;  // covers ≈ 30 px of unpredicted motion
  // While the motion is smooth (the last frame's prediction missed by less than
  // settled_error_px at every corner) LK runs settled_lk_levels levels (≈ 15 px for 1), on a
  // region half the margin smaller; a frame whose gate fails so is refined again with
  // lk_levels. settled_lk_levels = lk_levels: always lk_levels (main at 04dd8fd).
  int settled_lk_levels = 1;
  double settled_error_px = 4.0;
  // Hand the colour frame to the refiner, which converts the region it reads only; false: the
  // whole frame to grey first (main at 04dd8fd; ≈ 8 % of a tracked update).
  bool region_grey = true;
  // Template points per tracked frame (≤ DetectorConfig::max_track_points, whose 160 detection
  // keeps; 0: those). LK's cost follows the points; bench_tracker: 100 cost 0.89× of 160 with
  // the same tracking accuracy and mean tracked-pose error (0.768 vs 0.784 mm, seed 1).
  int track_points = 100;
  int iterations = 1;  // one LK pass per frame; the LK confirmation is the gate
  double min_confirmed_ratio = 0.5;
  int min_confirmed = 20;
  bool redetect_on_loss = true;  // the same frame, so a loss costs one detection, not a frame
  // Bounded search: every frame without a track runs exactly one detection attempt that costs
  // about one ½-scale full-frame detection, never the detector's full-resolution retry (that
  // retry quadrupled the worst frames). The attempts take turns: after a loss, the region
  // around the last quadrilateral at up to full resolution; and a cycle over the whole frame at
  // the detector's scale and four overlapping full-resolution tiles (a far object that the ½
  // image misses is found in its tile a few frames later). false: detect() as before.
  bool bounded_search = true;
  double region_margin = 0.35;  // of the last quadrilateral's size, added on each side
  int region_frames = 30;       // lost frames during which the region takes most turns
  // Scene features per search attempt (the strongest): SIFT's descriptors and the matching grow
  // with them, and a cluttered background otherwise doubles an attempt. ≤ 0: the detector's.
  int search_max_features = 800;
  // Sliced search: after a loss, every attempt searches at most this fraction of the pixels
  // (and of the features) of the whole frame at the detector's scale: the region around the
  // last quadrilateral on three frames of four, one of two overlapping halves of the frame on
  // the fourth; with nothing to go by, the halves and then four tiles take turns. Only the
  // very first attempt of a track (nothing seen yet) searches the whole frame. A whole-frame
  // attempt in a cluttered scene was what set the p99 (≈ 1.5× a median detection, frames
  // without the object included). 1: whole-frame turns as before (main at 84e2b78).
  double search_budget_fraction = 0.5;
};

struct TrackUpdate {
  Detection detection;
  TrackState state = TrackState::kSearching;
  bool redetected = false;   // a search attempt (a detection) ran in this frame
  double searched_px = 0.0;  // its pixels × scale² (PlanarDetector::last_searched_px)
};

class PlanarTracker {
 public:
  PlanarTracker(PlanarDetector& detector, TrackerConfig config = {});

  TrackUpdate update(const FrameView& frame);
  void reset();
  TrackState state() const { return state_; }

 private:
  bool track(const FrameView& frame, Detection& out);
  Detection search(const FrameView& frame);
  Detection sliced_search(const FrameView& frame, double full_budget_px);
  // The last quadrilateral's box grown by region_margin, clipped to the image; false when there
  // is none or it is too small to search.
  bool last_region(const cv::Size& size, cv::Rect& region) const;
  void remember_plane(const Detection& d);

  PlanarDetector* detector_;
  TrackerConfig config_;
  TrackState state_ = TrackState::kSearching;
  int template_index_ = -1;
  cv::Matx33d h_ = cv::Matx33d::eye();
  cv::Matx33d h_prev_ = cv::Matx33d::eye();
  bool has_prev_ = false;
  bool has_last_ = false;  // h_ holds the last tracked pose (the region to search after a loss)
  int lost_frames_ = 0;
  int search_step_ = 0;  // position in the whole-frame / tile cycle
  // The last depth-plane pose: its plane tells which pixels a closer surface hides next frame.
  bool has_plane_ = false;
  ObjectPose last_pose_;
  double last_scale_ = 1.0;
  // How far the last tracked frame's prediction was from its refined homography (max corner).
  double last_prediction_error_px_ = 1e9;
  cv::Mat no_mask_;
  cv::Mat grey_;
};

}  // namespace labmm::core::vision
