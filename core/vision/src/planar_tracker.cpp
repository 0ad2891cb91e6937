#include "labmm/core/vision/planar_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/quad_gate.hpp"

namespace labmm::core::vision {

PlanarTracker::PlanarTracker(PlanarDetector& detector, TrackerConfig config)
    : detector_(&detector), config_(config) {}

void PlanarTracker::reset() {
  state_ = TrackState::kSearching;
  template_index_ = -1;
  has_prev_ = false;
  has_last_ = false;
  lost_frames_ = 0;
  search_step_ = 0;
  has_plane_ = false;
  last_prediction_error_px_ = 1e9;
}

void PlanarTracker::remember_plane(const Detection& d) {
  has_plane_ = d.detected && d.has_pose && d.pose_method == PoseMethod::kDepthPlane;
  if (has_plane_) {
    last_pose_ = d.pose;
    last_scale_ = d.depth_scale;
  }
}

bool PlanarTracker::last_region(const cv::Size& size, cv::Rect& region) const {
  if (!has_last_ || template_index_ < 0) {
    return false;
  }
  const PlanarTemplate& tpl = detector_->template_at(template_index_);
  std::array<cv::Point2d, 4> q{};
  if (!project_corners(h_, tpl.width_px(), tpl.height_px(), q)) {
    return false;
  }
  const cv::Rect2d b = quad_bounds(q);
  const double m = config_.region_margin * std::max(b.width, b.height) + 16.0;
  region = cv::Rect(static_cast<int>(std::floor(b.x - m)), static_cast<int>(std::floor(b.y - m)),
                    static_cast<int>(std::ceil(b.width + 2.0 * m)),
                    static_cast<int>(std::ceil(b.height + 2.0 * m)));
  region &= cv::Rect(0, 0, size.width, size.height);
  return region.width >= 32 && region.height >= 32;
}

Detection PlanarTracker::search(const FrameView& frame) {
  if (!config_.bounded_search) {
    return detector_->detect(frame);
  }
  const cv::Size size = frame.image.size();
  const double s0 = detector_->config().detect_scale;
  const double base_scale = s0 > 0.0 && s0 < 1.0 ? s0 : 1.0;
  // The pixels one attempt may search: those of the whole frame at the detector's scale.
  const double budget_px = static_cast<double>(size.area()) * base_scale * base_scale;
  ++lost_frames_;
  const cv::Rect whole(0, 0, size.width, size.height);
  if (config_.search_budget_fraction < 1.0) {
    return sliced_search(frame, budget_px);
  }
  auto scale_for = [&](const cv::Rect& r) {
    return std::clamp(std::sqrt(budget_px / std::max(1, r.area())), base_scale, 1.0);
  };
  // Recently lost: the last region and the whole frame take turns (the region first, at up to
  // full resolution: an occluded or far object is found where it was).
  const bool recent = has_last_ && template_index_ >= 0 && lost_frames_ <= config_.region_frames;
  if (recent && lost_frames_ % 2 == 0) {
    return detector_->detect_region(frame, whole, base_scale, -1, config_.search_max_features);
  }
  cv::Rect region;
  if (recent && last_region(size, region)) {
    return detector_->detect_region(frame, region, scale_for(region), -1,
                                    config_.search_max_features);
  }
  // Nothing to go by: the whole frame at the detector's scale, then its tiles, one per frame.
  const int step = search_step_;
  search_step_ = (search_step_ + 1) % 5;
  if (step == 0 || base_scale >= 1.0) {
    return detector_->detect_region(frame, whole, base_scale, -1, config_.search_max_features);
  }
  // Tiles of 5/8 of the frame, overlapping by 1/4 of it: an object up to a quarter of the frame
  // wide lies whole inside one of them.
  const int tw = size.width * 5 / 8;
  const int th = size.height * 5 / 8;
  const int k = step - 1;
  const cv::Rect tile((k % 2) * (size.width - tw), (k / 2) * (size.height - th), tw, th);
  return detector_->detect_region(frame, tile, scale_for(tile), -1, config_.search_max_features);
}

Detection PlanarTracker::sliced_search(const FrameView& frame, double full_budget_px) {
  const cv::Size size = frame.image.size();
  const double s0 = detector_->config().detect_scale;
  const double base_scale = s0 > 0.0 && s0 < 1.0 ? s0 : 1.0;
  const double f = std::clamp(config_.search_budget_fraction, 0.05, 1.0);
  const int features =
      config_.search_max_features > 0
          ? std::max(50, static_cast<int>(std::lround(config_.search_max_features * f)))
          : -1;
  // A region's scale spends the attempt's pixel budget (up to full resolution for a small,
  // far cover); a large region — a near cover — is searched coarser, down to ¼, which its
  // size allows (a cover 400 px wide is still 100 px wide at ¼).
  auto attempt = [&](const cv::Rect& r) {
    const double scale =
        std::clamp(std::sqrt(f * full_budget_px / std::max(1, r.area())), 0.25, 1.0);
    return detector_->detect_region(frame, r, scale, -1, features);
  };
  // The first attempt of a track, with nothing seen yet: the whole frame, as a detection.
  if (!has_last_ && lost_frames_ == 1 && search_step_ == 0) {
    return detector_->detect_region(frame, cv::Rect(0, 0, size.width, size.height), base_scale, -1,
                                    config_.search_max_features);
  }
  // Halves of 5/8 of the width, overlapping by 1/4 of it, and tiles of 5/8 × 5/8.
  const int tw = size.width * 5 / 8;
  const int th = size.height * 5 / 8;
  const bool recent = has_last_ && lost_frames_ <= config_.region_frames;
  cv::Rect region;
  if (recent && lost_frames_ % 4 != 0 && last_region(size, region)) {
    return attempt(region);
  }
  const int step = search_step_;
  search_step_ = (search_step_ + 1) % (recent ? 2 : 6);
  if (step < 2) {
    return attempt(cv::Rect(step * (size.width - tw), 0, tw, size.height));
  }
  const int k = step - 2;
  return attempt(cv::Rect((k % 2) * (size.width - tw), (k / 2) * (size.height - th), tw, th));
}

bool PlanarTracker::track(const FrameView& frame, Detection& out) {
  // The refiner converts a colour frame over the region it reads only.
  if (!config_.region_grey && frame.image.channels() == 3) {
    cv::cvtColor(frame.image, grey_, cv::COLOR_BGR2GRAY);
  }
  const cv::Mat& image = !config_.region_grey && frame.image.channels() == 3 ? grey_ : frame.image;
  // Constant velocity in the image: H_pred = (H_k · H_{k−1}⁻¹) · H_k.
  cv::Matx33d pred = h_;
  if (has_prev_) {
    pred = h_ * h_prev_.inv() * h_;
    pred *= 1.0 / pred(2, 2);
  }
  HomographyRefiner& refiner = detector_->refiner(template_index_);
  const cv::Mat& occ =
      has_plane_ && detector_->config().depth_occlusion_mask
          ? detector_->occlusion_mask(frame, template_index_, pred, last_pose_, last_scale_)
          : no_mask_;
  auto passes = [&](const RefineResult& r) {
    return r.ok && r.confirmed >= config_.min_confirmed &&
           r.confirmed >= config_.min_confirmed_ratio * r.tried;
  };
  const int points =
      config_.track_points > 0 ? config_.track_points : detector_->config().max_track_points;
  const int levels = has_prev_ && last_prediction_error_px_ < config_.settled_error_px
                         ? std::min(config_.settled_lk_levels, config_.lk_levels)
                         : config_.lk_levels;
  RefineResult r = refiner.refine(image, pred, levels, config_.iterations, false, occ, points);
  if (!passes(r) && levels < config_.lk_levels) {
    // The motion changed more than the settled levels reach: the full pyramid.
    r = refiner.refine(image, pred, config_.lk_levels, config_.iterations, false, occ, points);
  }
  if (!r.ok && has_prev_) {
    // The velocity guess can overshoot when the motion reverses; retry from the last pose.
    r = refiner.refine(image, h_, config_.lk_levels, config_.iterations, false, occ, points);
  }
  if (!passes(r)) {
    return false;
  }
  const PlanarTemplate& tpl = detector_->template_at(template_index_);
  std::array<cv::Point2d, 4> qp{};
  std::array<cv::Point2d, 4> qr{};
  last_prediction_error_px_ = 1e9;
  if (project_corners(pred, tpl.width_px(), tpl.height_px(), qp) &&
      project_corners(r.h, tpl.width_px(), tpl.height_px(), qr)) {
    last_prediction_error_px_ = worst_corner_distance(qp, qr);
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
      remember_plane(d);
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
  u.detection = search(frame);
  u.searched_px = detector_->last_searched_px();
  if (u.detection.detected) {
    state_ = TrackState::kTracking;
    template_index_ = u.detection.template_index;
    h_ = u.detection.h;
    has_prev_ = false;
    has_last_ = true;
    lost_frames_ = 0;
    search_step_ = 0;
    remember_plane(u.detection);
  } else if (state_ != TrackState::kLost) {
    state_ = TrackState::kSearching;
  }
  u.state = state_;
  return u;
}

}  // namespace labmm::core::vision
