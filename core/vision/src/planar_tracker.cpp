#include "labmm/core/vision/planar_tracker.hpp"

#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/quad_gate.hpp"

namespace labmm::core::vision {

PlanarTracker::PlanarTracker(PlanarDetector& detector, TrackerConfig config)
    : detector_(&detector), config_(config) {}

void PlanarTracker::reset() {
  state_ = TrackState::kSearching;
  template_index_ = -1;
  has_prev_ = false;
}

bool PlanarTracker::track(const FrameView& frame, Detection& out) {
  if (frame.image.channels() == 3) {
    cv::cvtColor(frame.image, grey_, cv::COLOR_BGR2GRAY);
  } else {
    frame.image.copyTo(grey_);
  }
  // Constant velocity in the image: H_pred = (H_k · H_{k−1}⁻¹) · H_k.
  cv::Matx33d pred = h_;
  if (has_prev_) {
    pred = h_ * h_prev_.inv() * h_;
    pred *= 1.0 / pred(2, 2);
  }
  HomographyRefiner& refiner = detector_->refiner(template_index_);
  RefineResult r = refiner.refine(grey_, pred, config_.lk_levels, config_.iterations, false);
  if (!r.ok && has_prev_) {
    // The velocity guess can overshoot when the motion reverses; retry from the last pose.
    r = refiner.refine(grey_, h_, config_.lk_levels, config_.iterations, false);
  }
  if (!r.ok || r.confirmed < config_.min_confirmed ||
      r.confirmed < config_.min_confirmed_ratio * r.tried) {
    return false;
  }
  out = Detection{};
  out.matches = r.tried;
  out.inliers = r.confirmed;
  out.inlier_ratio = static_cast<double>(r.confirmed) / r.tried;
  out.ncc = -1.0;  // not measured while tracking
  detector_->finish(frame, template_index_, r.h, refiner.template_points(), refiner.image_points(),
                    out);
  return out.detected;
}

TrackUpdate PlanarTracker::update(const FrameView& frame) {
  TrackUpdate u;
  if (state_ == TrackState::kTracking) {
    Detection d;
    if (track(frame, d)) {
      h_prev_ = h_;
      h_ = d.h;
      has_prev_ = true;
      u.detection = std::move(d);
      u.state = state_;
      return u;
    }
    state_ = TrackState::kLost;
    has_prev_ = false;
    if (!config_.redetect_on_loss) {
      u.state = state_;
      return u;
    }
  }
  u.redetected = true;
  u.detection = detector_->detect(frame);
  if (u.detection.detected) {
    state_ = TrackState::kTracking;
    template_index_ = u.detection.template_index;
    h_ = u.detection.h;
    has_prev_ = false;
  } else if (state_ != TrackState::kLost) {
    state_ = TrackState::kSearching;
  }
  u.state = state_;
  return u;
}

}  // namespace labmm::core::vision
