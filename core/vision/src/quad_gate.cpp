#include "labmm/core/vision/quad_gate.hpp"

#include <algorithm>
#include <cmath>

namespace labmm::core::vision {

namespace {

double cross(const cv::Point2d& a, const cv::Point2d& b) {
  return a.x * b.y - a.y * b.x;
}
double length(const cv::Point2d& a) {
  return std::sqrt(a.x * a.x + a.y * a.y);
}

}  // namespace

const char* to_string(GateResult g) {
  switch (g) {
    case GateResult::kPassed:
      return "passed";
    case GateResult::kTooFewMatches:
      return "too_few_matches";
    case GateResult::kTooFewInliers:
      return "too_few_inliers";
    case GateResult::kLowInlierRatio:
      return "low_inlier_ratio";
    case GateResult::kDegenerateHomography:
      return "degenerate_homography";
    case GateResult::kNotConvex:
      return "not_convex";
    case GateResult::kMirrored:
      return "mirrored";
    case GateResult::kImplausibleSize:
      return "implausible_size";
    case GateResult::kImplausibleAspect:
      return "implausible_aspect";
    case GateResult::kRefinementFailed:
      return "refinement_failed";
    case GateResult::kLowCorrelation:
      return "low_correlation";
  }
  return "unknown";
}

bool project_corners(const cv::Matx33d& h, int template_w, int template_h,
                     std::array<cv::Point2d, 4>& corners) {
  const double w = template_w - 1.0;
  const double hh = template_h - 1.0;
  const std::array<cv::Vec3d, 4> src = {cv::Vec3d{0, 0, 1}, cv::Vec3d{w, 0, 1}, cv::Vec3d{w, hh, 1},
                                        cv::Vec3d{0, hh, 1}};
  double sign = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const cv::Vec3d p = h * src[i];
    if (!std::isfinite(p[2]) || std::abs(p[2]) < 1e-12) {
      return false;
    }
    if (i == 0) {
      sign = p[2];
    } else if (p[2] * sign <= 0.0) {
      return false;  // the plane's horizon crosses the template: corners behind the camera
    }
    corners[i] = {p[0] / p[2], p[1] / p[2]};
  }
  return true;
}

GateResult check_quadrilateral(const std::array<cv::Point2d, 4>& c, cv::Size image,
                               double template_aspect, const GateConfig& g) {
  for (const auto& p : c) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      return GateResult::kDegenerateHomography;
    }
  }
  // Image y points down, so the template's corner order turns clockwise on screen: every turn
  // has a positive cross product. All negative: a mirror image. Mixed: self-crossing or concave.
  int positive = 0;
  int negative = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const cv::Point2d e1 = c[(i + 1) % 4] - c[i];
    const cv::Point2d e2 = c[(i + 2) % 4] - c[(i + 1) % 4];
    const double z = cross(e1, e2);
    if (z > 0.0) {
      ++positive;
    } else if (z < 0.0) {
      ++negative;
    }
  }
  if (negative == 4) {
    return GateResult::kMirrored;
  }
  if (positive != 4) {
    return GateResult::kNotConvex;
  }
  std::array<double, 4> side{};
  for (std::size_t i = 0; i < 4; ++i) {
    side[i] = length(c[(i + 1) % 4] - c[i]);
  }
  if (*std::min_element(side.begin(), side.end()) < g.min_side_px) {
    return GateResult::kImplausibleSize;
  }
  // Shoelace area.
  double area2 = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    area2 += cross(c[i], c[(i + 1) % 4]);
  }
  const double area = 0.5 * std::abs(area2);
  if (area > g.max_area_fraction * image.area()) {
    return GateResult::kImplausibleSize;
  }
  // Interior angles: a plane seen at up to ~60° keeps its corners far from 0° and 180°.
  const double min_sin = std::sin(g.min_angle_deg * 3.141592653589793 / 180.0);
  for (std::size_t i = 0; i < 4; ++i) {
    const cv::Point2d a = c[(i + 3) % 4] - c[i];
    const cv::Point2d b = c[(i + 1) % 4] - c[i];
    const double s = std::abs(cross(a, b)) / (length(a) * length(b));
    if (s < min_sin) {
      return GateResult::kImplausibleAspect;
    }
  }
  const double horizontal = 0.5 * (side[0] + side[2]);
  const double vertical = 0.5 * (side[1] + side[3]);
  const double r = (horizontal / vertical) / template_aspect;
  if (std::max(r, 1.0 / r) > g.max_aspect_distortion) {
    return GateResult::kImplausibleAspect;
  }
  // Opposite sides of a plane tilted ≤ 60° differ by less than a factor of a few.
  const double ratio_tb = std::max(side[0], side[2]) / std::min(side[0], side[2]);
  const double ratio_lr = std::max(side[1], side[3]) / std::min(side[1], side[3]);
  if (ratio_tb > g.max_aspect_distortion || ratio_lr > g.max_aspect_distortion) {
    return GateResult::kImplausibleAspect;
  }
  return GateResult::kPassed;
}

cv::Rect2d quad_bounds(const std::array<cv::Point2d, 4>& q) {
  double x0 = q[0].x;
  double x1 = q[0].x;
  double y0 = q[0].y;
  double y1 = q[0].y;
  for (const auto& p : q) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

double worst_corner_distance(const std::array<cv::Point2d, 4>& a,
                             const std::array<cv::Point2d, 4>& b) {
  double w = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    w = std::max(w, cv::norm(a[i] - b[i]));
  }
  return w;
}

}  // namespace labmm::core::vision
