#include "labmm/core/vision/homography_refiner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace labmm::core::vision {

namespace {

constexpr int kWindow = 17;
constexpr int kMaxTemplateLevel = 4;
// Rows per band of the banded warp: short enough to follow a turned cover's outline, long
// enough that a warpPerspective call's set-up stays small against its pixels.
constexpr int kBandRows = 24;

cv::Point2f apply(const cv::Matx33d& h, const cv::Point2f& p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2])};
}

// Level-L pixel → level-0 pixel, for pyrDown's pixel-centre convention.
cv::Matx33d level_to_base(int level) {
  const double s = std::ldexp(1.0, level);
  const double o = 0.5 * s - 0.5;
  return {s, 0.0, o, 0.0, s, o, 0.0, 0.0, 1.0};
}

}  // namespace

HomographyRefiner::HomographyRefiner(const PlanarTemplate& tpl, const DetectorConfig& config)
    : tpl_(&tpl), config_(config) {
  pyramid_.push_back(tpl.grey());
  while (static_cast<int>(pyramid_.size()) <= kMaxTemplateLevel &&
         std::min(pyramid_.back().cols, pyramid_.back().rows) >= 32) {
    cv::Mat down;
    cv::pyrDown(pyramid_.back(), down);
    pyramid_.push_back(down);
  }
  // Corners well spread over the whole cover: the homography is best conditioned by points near
  // the edges, and spread points keep some alive under any partial occlusion.
  std::vector<cv::Point2f> corners;
  const double min_distance =
      std::max(3.0, std::sqrt(tpl.grey().total() / (6.0 * config.max_track_points)));
  cv::goodFeaturesToTrack(tpl.grey(), corners, config.max_track_points * 6, 0.002, min_distance,
                          cv::noArray(), 5, false);
  track_points_ = corners;
}

RefineResult HomographyRefiner::refine(const cv::Mat& grey, const cv::Matx33d& h_initial,
                                       int lk_levels, int iterations, bool with_ncc) {
  return refine(grey, h_initial, lk_levels, iterations, with_ncc, cv::Mat());
}

RefineResult HomographyRefiner::refine(const cv::Mat& grey, const cv::Matx33d& h_initial,
                                       int lk_levels, int iterations, bool with_ncc,
                                       const cv::Mat& occluded) {
  return refine(grey, h_initial, lk_levels, iterations, with_ncc, occluded,
                config_.max_track_points);
}

RefineResult HomographyRefiner::refine(const cv::Mat& grey, const cv::Matx33d& h_initial,
                                       int lk_levels, int iterations, bool with_ncc,
                                       const cv::Mat& occluded, int max_points) {
  RefineResult r;
  cv::Matx33d h = h_initial;
  const int points = std::clamp(max_points, 8, std::max(8, config_.max_track_points));
  for (int it = 0; it < iterations; ++it) {
    const bool last = it + 1 == iterations;
    if (!iterate(grey, h, it == 0 ? lk_levels : std::min(lk_levels, 1), r, last && with_ncc,
                 occluded, points)) {
      r.ok = false;
      return r;
    }
  }
  r.ok = true;
  r.h = h;
  return r;
}

bool HomographyRefiner::contrast_legacy(const cv::Mat& scene) {
  cv::Scalar m_s;
  cv::Scalar s_s;
  cv::Scalar m_t;
  cv::Scalar s_t;
  cv::meanStdDev(scene, m_s, s_s, mask_);
  cv::meanStdDev(warped_, m_t, s_t, mask_);
  if (s_t[0] < 1.0 || s_s[0] < 1.0) {
    return false;
  }
  const double alpha = s_s[0] / s_t[0];
  warped_.convertTo(warped_norm_, CV_8U, alpha, m_s[0] - alpha * m_t[0]);
  // Outside the cover the warped template is empty; fill it with the image itself, so that the
  // coarse LK levels (whose windows reach past the cover) see no false edge there.
  cv::bitwise_not(mask_, outside_);
  scene.copyTo(warped_norm_, outside_);
  return true;
}

bool HomographyRefiner::contrast_fused(const cv::Mat& scene) {
  // `warped_` is valid over `bands_`, which hold every mask pixel. Integer sums: exact.
  std::int64_t n = 0;
  std::int64_t ss = 0;
  std::int64_t ss2 = 0;
  std::int64_t st = 0;
  std::int64_t st2 = 0;
  for (const cv::Rect& b : bands_) {
    for (int y = b.y; y < b.y + b.height; ++y) {
      const auto* m = mask_.ptr<unsigned char>(y) + b.x;
      const auto* a = scene.ptr<unsigned char>(y) + b.x;
      const auto* w = warped_.ptr<unsigned char>(y) + b.x;
      for (int x = 0; x < b.width; ++x) {
        const std::int64_t k = m[x] != 0 ? 1 : 0;
        const std::int64_t va = a[x] * k;
        const std::int64_t vw = w[x] * k;
        n += k;
        ss += va;
        ss2 += va * va;
        st += vw;
        st2 += vw * vw;
      }
    }
  }
  if (n == 0) {
    return false;
  }
  const double dn = static_cast<double>(n);
  const double m_s = static_cast<double>(ss) / dn;
  const double m_t = static_cast<double>(st) / dn;
  const double s_s = std::sqrt(std::max(0.0, static_cast<double>(ss2) / dn - m_s * m_s));
  const double s_t = std::sqrt(std::max(0.0, static_cast<double>(st2) / dn - m_t * m_t));
  if (s_t < 1.0 || s_s < 1.0) {
    return false;
  }
  const double alpha = s_s / s_t;
  const auto fa = static_cast<float>(alpha);
  const auto fb = static_cast<float>(m_s - alpha * m_t);
  // Outside the cover the warped template is empty; the image itself fills it, so that the
  // coarse LK levels (whose windows reach past the cover) see no false edge there.
  scene.copyTo(warped_norm_);
  for (const cv::Rect& b : bands_) {
    for (int y = b.y; y < b.y + b.height; ++y) {
      const auto* m = mask_.ptr<unsigned char>(y) + b.x;
      const auto* w = warped_.ptr<unsigned char>(y) + b.x;
      auto* o = warped_norm_.ptr<unsigned char>(y) + b.x;
      for (int x = 0; x < b.width; ++x) {
        if (m[x] != 0) {
          o[x] = cv::saturate_cast<unsigned char>(static_cast<float>(w[x]) * fa + fb);
        }
      }
    }
  }
  return true;
}

bool HomographyRefiner::iterate(const cv::Mat& grey, cv::Matx33d& h, int lk_levels, RefineResult& r,
                                bool compute_ncc, const cv::Mat& occluded, int max_points) {
  const int tw = tpl_->width_px();
  const int th = tpl_->height_px();
  std::array<cv::Point2f, 4> quad;
  const std::array<cv::Point2f, 4> tc = {
      cv::Point2f(0, 0), cv::Point2f(static_cast<float>(tw - 1), 0),
      cv::Point2f(static_cast<float>(tw - 1), static_cast<float>(th - 1)),
      cv::Point2f(0, static_cast<float>(th - 1))};
  for (std::size_t i = 0; i < 4; ++i) {
    quad[i] = apply(h, tc[i]);
    if (!std::isfinite(quad[i].x) || !std::isfinite(quad[i].y)) {
      return false;
    }
  }
  const int margin = (kWindow / 2 + 2) << lk_levels;
  cv::Rect2f box = cv::boundingRect(std::vector<cv::Point2f>(quad.begin(), quad.end()));
  cv::Rect roi(static_cast<int>(std::floor(box.x)) - margin,
               static_cast<int>(std::floor(box.y)) - margin,
               static_cast<int>(std::ceil(box.width)) + 2 * margin,
               static_cast<int>(std::ceil(box.height)) + 2 * margin);
  roi &= cv::Rect(0, 0, grey.cols, grey.rows);
  if (roi.width < 2 * kWindow || roi.height < 2 * kWindow) {
    return false;
  }
  // Template level whose pixels are about one image pixel (no aliasing when minified).
  const double area_img =
      std::abs(cv::contourArea(std::vector<cv::Point2f>(quad.begin(), quad.end())));
  const double minification = std::sqrt(static_cast<double>(tw) * th / std::max(area_img, 1.0));
  int level = 0;
  while (level + 1 < static_cast<int>(pyramid_.size()) &&
         std::ldexp(1.0, level + 1) <= minification * 1.2) {
    ++level;
  }
  mask_.create(roi.size(), CV_8U);
  mask_.setTo(0);
  std::array<cv::Point, 4> q_roi;
  // Shrunk by 2 px so the warp's blended border stays outside the statistics.
  const cv::Point2f qc = 0.25F * (quad[0] + quad[1] + quad[2] + quad[3]);
  for (std::size_t i = 0; i < 4; ++i) {
    cv::Point2f d = qc - quad[i];
    const float n = std::sqrt(d.dot(d));
    const cv::Point2f p = quad[i] + (n > 3.0F ? d * (2.0F / n) : cv::Point2f(0, 0));
    q_roi[i] = cv::Point(cvRound(p.x - static_cast<float>(roi.x)),
                         cvRound(p.y - static_cast<float>(roi.y)));
  }
  cv::fillConvexPoly(mask_, q_roi.data(), 4, cv::Scalar(255));
  if (!occluded.empty() && occluded.size() == grey.size()) {
    mask_.setTo(0, occluded(roi));
  }
  // Where the warped template is needed: under the mask only (elsewhere the LK image is the
  // scene itself). Bands of rows, each as wide as the (convex) mask polygon is in it: a turned
  // or tilted cover fills half to two thirds of its bounding box.
  bands_.clear();
  if (options_.warp_cover_only) {
    int y_lo = roi.height;
    int y_hi = -1;
    for (const auto& q : q_roi) {
      y_lo = std::min(y_lo, q.y);
      y_hi = std::max(y_hi, q.y);
    }
    y_lo = std::max(0, y_lo);
    y_hi = std::min(roi.height - 1, y_hi);
    for (int y0 = y_lo; y0 <= y_hi; y0 += kBandRows) {
      const int y1 = std::min(y_hi, y0 + kBandRows - 1);
      double x_lo = 1e18;
      double x_hi = -1e18;
      for (std::size_t k = 0; k < 4; ++k) {
        const cv::Point a = q_roi[k];
        const cv::Point b = q_roi[(k + 1) % 4];
        // The edge clipped to the band's rows and one more on each side: the rasterised edge
        // of a shallow side reaches half a row's run past the row's centre.
        const double lo = y0 - 1.0;
        const double hi = y1 + 1.0;
        if (std::max(a.y, b.y) < lo || std::min(a.y, b.y) > hi) {
          continue;
        }
        const double ya = std::clamp(static_cast<double>(std::min(a.y, b.y)), lo, hi);
        const double yb = std::clamp(static_cast<double>(std::max(a.y, b.y)), lo, hi);
        for (const double y : {ya, yb}) {
          const double t = a.y == b.y ? 0.0 : (y - a.y) / static_cast<double>(b.y - a.y);
          const double x = a.x + std::clamp(t, 0.0, 1.0) * (b.x - a.x);
          x_lo = std::min(x_lo, a.y == b.y ? std::min(a.x, b.x) : x);
          x_hi = std::max(x_hi, a.y == b.y ? std::max(a.x, b.x) : x);
        }
      }
      if (x_hi < x_lo) {
        continue;
      }
      const cv::Rect band =
          cv::Rect(static_cast<int>(std::floor(x_lo)) - 1, y0,
                   static_cast<int>(std::ceil(x_hi) - std::floor(x_lo)) + 3, y1 - y0 + 1) &
          cv::Rect(0, 0, roi.width, roi.height);
      if (band.width > 0 && band.height > 0) {
        bands_.push_back(band);
      }
    }
    if (bands_.empty()) {
      return false;
    }
  } else {
    bands_.emplace_back(0, 0, roi.width, roi.height);
  }
  warped_.create(roi.size(), CV_8U);
  const cv::Matx33d to_base = h * level_to_base(level);
  for (const cv::Rect& b : bands_) {
    const cv::Matx33d to_band(1.0, 0.0, -(roi.x + b.x), 0.0, 1.0, -(roi.y + b.y), 0.0, 0.0, 1.0);
    cv::Mat out = warped_(b);
    cv::warpPerspective(pyramid_[static_cast<std::size_t>(level)], out, to_band * to_base, b.size(),
                        cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  // A colour image is converted over the region only (the tracker's frames: a whole-frame
  // conversion cost ≈ 8 % of a tracked update).
  cv::Mat scene;
  if (grey.channels() == 1) {
    scene = grey(roi);
  } else {
    cv::cvtColor(grey(roi), scene_grey_,
                 grey.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    scene = scene_grey_;
  }
  // The legacy statistics read the whole region, so a banded warp takes the fused pass.
  const bool fused = options_.fused_contrast || options_.warp_cover_only;
  if (!(fused ? contrast_fused(scene) : contrast_legacy(scene))) {
    return false;
  }

  // Template points inside the ROI, thinned to one per image cell so a small (far) object does
  // not pile several points into one LK window.
  const double cell = std::max(5.0, std::sqrt(area_img / std::max(1, max_points)));
  const int gx = static_cast<int>(roi.width / cell) + 1;
  const int gy = static_cast<int>(roi.height / cell) + 1;
  cell_owner_.assign(static_cast<std::size_t>(gx * gy), 0);
  roi_points_.clear();
  src_.clear();
  const float border = static_cast<float>(kWindow / 2 + 1);
  for (const auto& tp : track_points_) {
    const cv::Point2f ip =
        apply(h, tp) - cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    if (ip.x < border || ip.y < border || ip.x > static_cast<float>(roi.width) - border ||
        ip.y > static_cast<float>(roi.height) - border) {
      continue;
    }
    // The whole LK window must lie on the cover: outside it the warped template is black and
    // the image shows the background, and such a point never follows.
    const int hx = kWindow / 2;
    const int px = cvRound(ip.x);
    const int py = cvRound(ip.y);
    if (mask_.at<unsigned char>(py, px) == 0 || mask_.at<unsigned char>(py - hx, px - hx) == 0 ||
        mask_.at<unsigned char>(py - hx, px + hx) == 0 ||
        mask_.at<unsigned char>(py + hx, px - hx) == 0 ||
        mask_.at<unsigned char>(py + hx, px + hx) == 0) {
      continue;
    }
    const std::size_t c =
        static_cast<std::size_t>(static_cast<int>(static_cast<double>(ip.y) / cell) * gx +
                                 static_cast<int>(static_cast<double>(ip.x) / cell));
    if (cell_owner_[c] != 0) {
      continue;
    }
    cell_owner_[c] = 1;
    roi_points_.push_back(ip);
    src_.push_back(tp);
    if (static_cast<int>(src_.size()) >= max_points) {
      break;
    }
  }
  r.tried = static_cast<int>(src_.size());
  if (r.tried < 8) {
    return false;
  }
  roi_next_ = roi_points_;
  cv::calcOpticalFlowPyrLK(warped_norm_, scene, roi_points_, roi_next_, status_, err_,
                           cv::Size(kWindow, kWindow), lk_levels,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                            options_.lk_max_iterations, options_.lk_epsilon_px),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::size_t n = 0;
  dst_.resize(src_.size());
  for (std::size_t i = 0; i < src_.size(); ++i) {
    if (status_[i] == 0) {
      continue;
    }
    src_[n] = src_[i];
    dst_[n] = roi_next_[i] + cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    ++n;
  }
  src_.resize(n);
  dst_.resize(n);
  r.followed = static_cast<int>(n);
  if (n < 8) {
    return false;
  }
  cv::Matx33d h_fit;
  if (options_.compact_fit) {
    if (!fit_.fit(src_, dst_, 1.5, 500, 0.999, inlier_mask_, h_fit)) {
      return false;
    }
  } else {
    const cv::Mat hm = cv::findHomography(src_, dst_, cv::RANSAC, 1.5, inlier_mask_, 500, 0.999);
    if (hm.empty()) {
      return false;
    }
    h_fit = cv::Matx33d(hm);
  }
  inlier_template_.clear();
  inlier_image_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (inlier_mask_[i] != 0) {
      inlier_template_.push_back(src_[i]);
      inlier_image_.push_back(dst_[i]);
    }
  }
  r.confirmed = static_cast<int>(inlier_template_.size());
  if (r.confirmed < 8) {
    return false;
  }
  // Least squares + Levenberg–Marquardt on the inliers only (RobustHomography::fit ends so).
  if (options_.compact_fit) {
    h = h_fit;
  } else {
    const cv::Mat hl = cv::findHomography(inlier_template_, inlier_image_, 0);
    h = hl.empty() ? h_fit : cv::Matx33d(hl);
  }
  if (config_.trim_residuals) {
    // RANSAC's 1.5 px admits points that LK pulled part way (a window across an occluder's or a
    // highlight's edge); good points agree to ~0.2 px. Drop residuals beyond 3 robust sigmas
    // (at least 0.5 px) and fit once more.
    residuals_.resize(inlier_template_.size());
    for (std::size_t i = 0; i < inlier_template_.size(); ++i) {
      const cv::Point2f d = apply(h, inlier_template_[i]) - inlier_image_[i];
      residuals_[i] = std::sqrt(d.dot(d));
    }
    std::vector<float>& sorted = err_;  // reused scratch: LK's errors are no longer needed
    sorted = residuals_;
    std::nth_element(sorted.begin(),
                     sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const float cut = std::max(0.5F, 3.0F * 1.4826F * sorted[sorted.size() / 2]);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < inlier_template_.size(); ++i) {
      if (residuals_[i] <= cut) {
        inlier_template_[kept] = inlier_template_[i];
        inlier_image_[kept] = inlier_image_[i];
        ++kept;
      }
    }
    if (kept < inlier_template_.size() && kept >= 8) {
      inlier_template_.resize(kept);
      inlier_image_.resize(kept);
      r.confirmed = static_cast<int>(kept);
      if (options_.compact_fit) {
        fit_.refine(inlier_template_, inlier_image_, h);
      } else {
        const cv::Mat hl = cv::findHomography(inlier_template_, inlier_image_, 0);
        if (!hl.empty()) {
          h = cv::Matx33d(hl);
        }
      }
    }
  }
  double sq = 0.0;
  for (std::size_t i = 0; i < inlier_template_.size(); ++i) {
    const cv::Point2f d = apply(h, inlier_template_[i]) - inlier_image_[i];
    sq += static_cast<double>(d.dot(d));
  }
  r.rms_px = std::sqrt(sq / static_cast<double>(inlier_template_.size()));
  if (compute_ncc) {
    // Zero-mean normalised correlation in a 4×4 grid of cells over the quadrilateral, on every
    // second pixel; the result is the median over the cells. A closer patch hiding 30 % of the
    // cover spoils its own cells only, while a wrong homography spoils all of them.
    constexpr int kCells = 4;
    std::array<std::array<double, 6>, kCells * kCells> acc{};
    for (int y = 0; y < mask_.rows; y += 2) {
      const auto* m = mask_.ptr<unsigned char>(y);
      const auto* a = warped_norm_.ptr<unsigned char>(y);
      const auto* b = scene.ptr<unsigned char>(y);
      const int cy = std::min(kCells - 1, y * kCells / mask_.rows);
      for (int x = 0; x < mask_.cols; x += 2) {
        if (m[x] == 0) {
          continue;
        }
        const int cx = std::min(kCells - 1, x * kCells / mask_.cols);
        auto& c = acc[static_cast<std::size_t>(cy * kCells + cx)];
        const double va = a[x];
        const double vb = b[x];
        c[0] += va;
        c[1] += vb;
        c[2] += va * va;
        c[3] += vb * vb;
        c[4] += va * vb;
        c[5] += 1.0;
      }
    }
    std::array<double, kCells * kCells> cell_ncc{};
    std::size_t valid = 0;
    for (const auto& c : acc) {
      if (c[5] < 24.0) {
        continue;
      }
      const double cn = c[5];
      const double cov = c[4] / cn - (c[0] / cn) * (c[1] / cn);
      const double va = c[2] / cn - (c[0] / cn) * (c[0] / cn);
      const double vb = c[3] / cn - (c[1] / cn) * (c[1] / cn);
      if (va < 4.0) {
        continue;  // the template is flat there: the cell says nothing either way
      }
      cell_ncc[valid++] = cov / std::sqrt(std::max(va * vb, 1e-12));
    }
    if (valid > 0) {
      std::nth_element(cell_ncc.begin(), cell_ncc.begin() + static_cast<std::ptrdiff_t>(valid / 2),
                       cell_ncc.begin() + static_cast<std::ptrdiff_t>(valid));
      r.ncc = cell_ncc[valid / 2];
    }
  }
  return true;
}

}  // namespace labmm::core::vision
