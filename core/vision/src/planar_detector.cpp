#include "labmm/core/vision/planar_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/pose_estimators.hpp"
#include "labmm/core/vision/quad_gate.hpp"

namespace labmm::core::vision {

PlanarDetector::PlanarDetector(DetectorConfig config)
    : config_(config), extractor_(config), rng_(config.seed) {}

TemplateFeatures PlanarDetector::extract_template_features(const PlanarTemplate& tpl) {
  TemplateFeatures f;
  extractor_.extract(tpl.grey(), config_.max_template_features, f.keypoints, f.descriptors);
  return f;
}

std::string PlanarDetector::template_extraction_key() const {
  // %a: the threshold's exact bits, so two configurations that differ at all differ here.
  char buf[128];
  std::snprintf(buf, sizeof buf, "feature=%d layers=%d contrast=%a max=%d",
                static_cast<int>(config_.feature), config_.sift_octave_layers,
                config_.sift_contrast_threshold, config_.max_template_features);
  return buf;
}

int PlanarDetector::add_template(const PlanarTemplate& tpl) {
  return add_template(tpl, extract_template_features(tpl));
}

int PlanarDetector::add_template(const PlanarTemplate& tpl, const TemplateFeatures& features) {
  std::vector<cv::KeyPoint> kp = features.keypoints;
  cv::Mat desc = features.descriptors;
  if (config_.min_feature_image_px > 0.0 && config_.nearest_distance_m > 0.0 && !kp.empty()) {
    const double m_max =
        config_.focal_hint_px * (tpl.width_m() / tpl.width_px()) / config_.nearest_distance_m;
    const double min_size = config_.min_feature_image_px / m_max;
    std::vector<cv::KeyPoint> kept;
    cv::Mat kept_desc;
    for (std::size_t i = 0; i < kp.size(); ++i) {
      if (static_cast<double>(kp[i].size) >= min_size) {
        kept.push_back(kp[i]);
        kept_desc.push_back(desc.row(static_cast<int>(i)));
      }
    }
    // A template so small that nothing survives keeps all of its features.
    if (kept.size() >= 16) {
      kp = std::move(kept);
      desc = kept_desc;
    }
  }
  auto entry = std::make_unique<TemplateEntry>(tpl, config_);
  entry->keypoints = std::move(kp);
  entry->first_row = all_descriptors_.rows;
  if (!desc.empty()) {
    if (all_descriptors_.empty()) {
      all_descriptors_ = desc.clone();
    } else {
      cv::vconcat(all_descriptors_, desc, all_descriptors_);
    }
  }
  row_template_.resize(static_cast<std::size_t>(all_descriptors_.rows),
                       static_cast<int>(templates_.size()));
  templates_.push_back(std::move(entry));
  matcher_ = std::make_unique<TemplateMatcher>(config_, all_descriptors_);
  return static_cast<int>(templates_.size()) - 1;
}

void PlanarDetector::make_grey(const cv::Mat& image) {
  if (image.channels() == 3) {
    cv::cvtColor(image, grey_, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey_, cv::COLOR_BGRA2GRAY);
  } else {
    image.copyTo(grey_);
  }
}

Detection PlanarDetector::detect(const FrameView& frame, int only) {
  make_grey(frame.image);
  searched_px_ = 0.0;
  const double s = config_.detect_scale;
  const bool scaled = s > 0.0 && s < 1.0;
  const cv::Rect whole(0, 0, grey_.cols, grey_.rows);
  Detection d = detect_at(frame, only, scaled ? s : 1.0, whole);
  if (!d.detected && scaled && config_.full_resolution_fallback) {
    Detection full = detect_at(frame, only, std::clamp(config_.fallback_scale, s, 1.0), whole);
    if (full.detected || static_cast<int>(full.gate) > static_cast<int>(d.gate)) {
      d = std::move(full);
    }
  }
  return d;
}

Detection PlanarDetector::detect_region(const FrameView& frame, const cv::Rect& region,
                                        double scale, int only, int max_features) {
  make_grey(frame.image);
  searched_px_ = 0.0;
  const cv::Rect r = region & cv::Rect(0, 0, grey_.cols, grey_.rows);
  if (r.width < 16 || r.height < 16 || !(scale > 0.0)) {
    return Detection{};
  }
  return detect_at(frame, only, std::min(scale, 1.0), r, max_features);
}

Detection PlanarDetector::detect_at(const FrameView& frame, int only, double scale,
                                    const cv::Rect& region, int max_features) {
  region_origin_ = cv::Point2f(static_cast<float>(region.x), static_cast<float>(region.y));
  searched_px_ += static_cast<double>(region.area()) * scale * scale;
  const cv::Mat src = grey_(region);
  // The feature budget (max_scene_features is that of a ½-scale frame) follows the square root
  // of the pixels searched: twice it for the full-resolution frame, less for a small region.
  int budget = config_.max_scene_features;
  if (budget > 0) {
    const double pixels = static_cast<double>(region.area()) * scale * scale /
                          (static_cast<double>(grey_.total()) * 0.25);
    budget = static_cast<int>(std::lround(budget * std::clamp(std::sqrt(pixels), 0.25, 2.0)));
  }
  if (max_features > 0) {
    budget = budget > 0 ? std::min(budget, max_features) : max_features;
  }
  if (scale < 1.0) {
    cv::resize(src, small_, cv::Size(), scale, scale, cv::INTER_AREA);
    extractor_.extract(small_, budget, scene_keypoints_, scene_descriptors_);
  } else {
    extractor_.extract(src, budget, scene_keypoints_, scene_descriptors_);
  }
  if (matcher_) {
    matcher_->match(scene_descriptors_, all_matches_);
  } else {
    all_matches_.clear();
  }
  Detection best;
  for (int i = 0; i < template_count(); ++i) {
    if (only >= 0 && i != only) {
      continue;
    }
    Detection d = detect_one(frame, i, scale);
    if (d.detected && (!best.detected || d.confidence > best.confidence)) {
      best = std::move(d);
    } else if (!best.detected && static_cast<int>(d.gate) > static_cast<int>(best.gate)) {
      best = std::move(d);  // report the furthest gate reached
    }
  }
  return best;
}

Detection PlanarDetector::detect_one(const FrameView& frame, int index, double scale) {
  TemplateEntry& e = *templates_[static_cast<std::size_t>(index)];
  Detection d;
  d.template_index = index;
  matches_.clear();
  for (const auto& m : all_matches_) {
    if (row_template_[static_cast<std::size_t>(m.template_index)] == index) {
      matches_.push_back({m.template_index - e.first_row, m.scene_index, m.distance});
    }
  }

  d.matches = static_cast<int>(matches_.size());
  if (d.matches < std::max(4, config_.gates.min_inliers)) {
    d.gate = GateResult::kTooFewMatches;
    return d;
  }
  // Keypoints of the downscaled image back to full-resolution pixel centres.
  const double s = scale;
  src_.clear();
  dst_.clear();
  for (const auto& m : matches_) {
    src_.push_back(e.keypoints[static_cast<std::size_t>(m.template_index)].pt);
    const cv::Point2f p = scene_keypoints_[static_cast<std::size_t>(m.scene_index)].pt;
    dst_.emplace_back(
        static_cast<float>((static_cast<double>(p.x) + 0.5) / s - 0.5) + region_origin_.x,
        static_cast<float>((static_cast<double>(p.y) + 0.5) / s - 0.5) + region_origin_.y);
  }
  const int method = config_.homography == HomographyMethod::kUsac ? cv::USAC_MAGSAC : cv::RANSAC;
  const cv::Mat hm =
      cv::findHomography(src_, dst_, method, config_.ransac_threshold_px, mask_, 2000, 0.999);
  if (hm.empty()) {
    d.gate = GateResult::kDegenerateHomography;
    return d;
  }
  int inliers = 0;
  for (const auto m : mask_) {
    inliers += m != 0 ? 1 : 0;
  }
  d.inliers = inliers;
  d.inlier_ratio = static_cast<double>(inliers) / d.matches;
  if (inliers < config_.gates.min_inliers) {
    d.gate = GateResult::kTooFewInliers;
    return d;
  }
  if (d.inlier_ratio < config_.gates.min_inlier_ratio) {
    d.gate = GateResult::kLowInlierRatio;
    return d;
  }
  cv::Matx33d h(hm);
  const cv::Size image_size = frame.image.size();
  const double aspect = static_cast<double>(e.tpl->width_px()) / e.tpl->height_px();
  if (!project_corners(h, e.tpl->width_px(), e.tpl->height_px(), d.corners)) {
    d.gate = GateResult::kDegenerateHomography;
    return d;
  }
  d.gate = check_quadrilateral(d.corners, image_size, aspect, config_.gates);
  if (d.gate != GateResult::kPassed) {
    return d;
  }
  std::vector<cv::Point2f> tp;
  std::vector<cv::Point2f> ip;
  if (config_.refine) {
    RefineResult r;
    if (config_.depth_occlusion_mask && !frame.depth.empty() && config_.refine_iterations >= 2) {
      // First pass, then the pose it gives tells which pixels a closer surface hides, and the
      // remaining passes leave those out.
      r = e.refiner.refine(grey_, h, 2, 1, false);
      if (r.ok) {
        PoseInput in;
        in.tpl = e.tpl.get();
        in.camera = frame.camera;
        in.h = r.h;
        in.template_points = &e.refiner.template_points();
        in.image_points = &e.refiner.image_points();
        in.depth = frame.depth;
        in.depth_unit_m = frame.depth_unit_m;
        rng_ = SeededRng(config_.seed);
        ObjectPose p;
        const DepthPlaneResult pr =
            estimate_pose_depth_plane(in, rng_, config_.min_depth_samples, p);
        const cv::Mat& occ =
            pr.ok ? occlusion_mask(frame, index, r.h, p, pr.depth_scale) : no_mask_;
        r = e.refiner.refine(grey_, r.h, 1, config_.refine_iterations - 1, true, occ);
      }
    } else {
      r = e.refiner.refine(grey_, h, 2, config_.refine_iterations);
    }
    if (!r.ok || r.confirmed < config_.gates.min_refined_points ||
        r.confirmed < config_.gates.min_refined_ratio * r.tried) {
      d.gate = GateResult::kRefinementFailed;
      return d;
    }
    d.ncc = r.ncc;
    if (r.ncc < config_.gates.min_ncc) {
      d.gate = GateResult::kLowCorrelation;
      return d;
    }
    h = r.h;
    tp = e.refiner.template_points();
    ip = e.refiner.image_points();
    d.inliers = r.confirmed;
    d.inlier_ratio = static_cast<double>(r.confirmed) / r.tried;
  } else {
    for (std::size_t i = 0; i < mask_.size(); ++i) {
      if (mask_[i] != 0) {
        tp.push_back(src_[i]);
        ip.push_back(dst_[i]);
      }
    }
  }
  finish(frame, index, h, tp, ip, d);
  return d;
}

const cv::Mat& PlanarDetector::occlusion_mask(const FrameView& frame, int template_index,
                                              const cv::Matx33d& h, const ObjectPose& pose,
                                              double depth_scale) {
  if (frame.depth.empty() || frame.depth.type() != CV_16UC1 || !(depth_scale > 0.0)) {
    return no_mask_;
  }
  const PlanarTemplate& tpl = *templates_[static_cast<std::size_t>(template_index)]->tpl;
  std::array<cv::Point2d, 4> q{};
  if (!project_corners(h, tpl.width_px(), tpl.height_px(), q)) {
    return no_mask_;
  }
  const cv::Rect2d b = quad_bounds(q);
  const cv::Rect image(0, 0, frame.depth.cols, frame.depth.rows);
  const cv::Rect box =
      cv::Rect(static_cast<int>(std::floor(b.x)) - 2, static_cast<int>(std::floor(b.y)) - 2,
               static_cast<int>(std::ceil(b.width)) + 5,
               static_cast<int>(std::ceil(b.height)) + 5) &
      image;
  if (box.width <= 0 || box.height <= 0) {
    return no_mask_;
  }
  // The plane in the depth camera's (scaled) units: n·X = d·scale.
  const cv::Vec3d n = pose.r * cv::Vec3d(0.0, 0.0, 1.0);
  const double d = n.dot(pose.t_m) * depth_scale;
  occluded_.create(frame.depth.size(), CV_8U);
  occluded_.setTo(0);
  // Every second pixel of every second row, each marking its 2×2 block (the growing below is
  // far wider): n·ray(u, v) is linear in u, so a row costs a multiply-add per sample.
  const CameraIntrinsics& k = frame.camera;
  const double a = n[0] / k.fx_px;
  int count = 0;
  for (int v = box.y; v < box.y + box.height; v += 2) {
    const auto* z = frame.depth.ptr<std::uint16_t>(v);
    auto* o0 = occluded_.ptr<unsigned char>(v);
    auto* o1 = occluded_.ptr<unsigned char>(std::min(v + 1, occluded_.rows - 1));
    const double row = n[1] * (v - k.cy_px) / k.fy_px + n[2] - a * k.cx_px;
    for (int u = box.x; u < box.x + box.width; u += 2) {
      if (z[u] == 0) {
        continue;  // no measurement: no evidence either way
      }
      const double denom = row + a * u;
      if (std::abs(denom) < 1e-6) {
        continue;
      }
      const double z_plane = d / denom;
      const double z_m = z[u] * frame.depth_unit_m;
      if (z_m < z_plane - std::max(0.008, config_.occlusion_margin * z_plane)) {
        const int u1 = std::min(u + 1, occluded_.cols - 1);
        o0[u] = o0[u1] = o1[u] = o1[u1] = 255;
        ++count;
      }
    }
  }
  // A few stray samples are depth noise, not an occluder.
  if (count < 8) {
    return no_mask_;
  }
  // Grown by half an LK window (17 px), so no point's window reaches onto the occluder.
  constexpr int kGrow = 9;
  const cv::Rect grown =
      cv::Rect(box.x - kGrow, box.y - kGrow, box.width + 2 * kGrow, box.height + 2 * kGrow) & image;
  cv::dilate(occluded_(grown), occluded_grown_,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * kGrow + 1, 2 * kGrow + 1)));
  occluded_grown_.copyTo(occluded_(grown));
  return occluded_;
}

void PlanarDetector::finish(const FrameView& frame, int template_index, const cv::Matx33d& h,
                            const std::vector<cv::Point2f>& template_points,
                            const std::vector<cv::Point2f>& image_points, Detection& d) {
  const TemplateEntry& e = *templates_[static_cast<std::size_t>(template_index)];
  d.template_index = template_index;
  d.h = h * (1.0 / h(2, 2));
  if (!project_corners(d.h, e.tpl->width_px(), e.tpl->height_px(), d.corners)) {
    d.detected = false;
    d.gate = GateResult::kDegenerateHomography;
    return;
  }
  const double aspect = static_cast<double>(e.tpl->width_px()) / e.tpl->height_px();
  d.gate = check_quadrilateral(d.corners, frame.image.size(), aspect, config_.gates);
  if (d.gate != GateResult::kPassed) {
    d.detected = false;
    return;
  }
  d.detected = true;
  d.template_points = template_points;
  d.image_points = image_points;
  PoseInput in;
  in.tpl = e.tpl.get();
  in.camera = frame.camera;
  in.h = d.h;
  in.template_points = &d.template_points;
  in.image_points = &d.image_points;
  in.depth = frame.depth;
  in.depth_unit_m = frame.depth_unit_m;
  d.has_pose = false;
  double pose_quality = 0.5;
  // The plane RANSAC draws from a generator reseeded per frame: the same frame, the same pose.
  rng_ = SeededRng(config_.seed);
  switch (config_.pose) {
    case PoseMethod::kThreePoint:
      d.has_pose = estimate_pose_three_point(in, d.pose);
      d.pose_method = PoseMethod::kThreePoint;
      break;
    case PoseMethod::kIppe:
      d.has_pose = estimate_pose_ippe(in, d.pose);
      d.pose_method = PoseMethod::kIppe;
      break;
    case PoseMethod::kDepthPlane:
    case PoseMethod::kAuto: {
      const DepthPlaneResult r =
          estimate_pose_depth_plane(in, rng_, config_.min_depth_samples, d.pose);
      if (r.ok) {
        d.has_pose = true;
        d.pose_method = PoseMethod::kDepthPlane;
        d.depth_scale = r.depth_scale;
        pose_quality = static_cast<double>(r.plane_inliers) / std::max(1, r.samples);
        // A depth scale far from 1 means the depth and the template's metric size disagree.
        pose_quality *= std::exp(-std::abs(r.depth_scale - 1.0) / 0.05);
      } else if (config_.pose == PoseMethod::kAuto) {
        d.has_pose = estimate_pose_ippe(in, d.pose);
        d.pose_method = PoseMethod::kIppe;
      }
      break;
    }
  }
  const double support = 1.0 - std::exp(-static_cast<double>(d.inliers) / 20.0);
  const double ratio = std::clamp(d.inlier_ratio, 0.0, 1.0);
  const double ncc = (config_.refine && d.ncc >= 0.0) ? std::clamp(d.ncc, 0.0, 1.0) : 1.0;
  d.confidence = support * (0.5 + 0.5 * ratio) * (0.5 + 0.5 * ncc) *
                 (d.has_pose ? (0.8 + 0.2 * pose_quality) : 0.6);
}

}  // namespace labmm::core::vision
