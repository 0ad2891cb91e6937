#pragma once
// Geometric gates on a detected homography: an absent object must never be "detected", and a
// RANSAC model fitted to a handful of chance matches is usually a twisted, mirrored, tiny or
// stretched quadrilateral.
#include <array>

#include <opencv2/core.hpp>

#include "labmm/core/vision/detection.hpp"
#include "labmm/core/vision/detector_config.hpp"

namespace labmm::core::vision {

// The template corners (w, h in pixels) mapped by h; false when a corner maps to infinity or
// behind the camera (the homogeneous scale changes sign).
bool project_corners(const cv::Matx33d& h, int template_w, int template_h,
                     std::array<cv::Point2d, 4>& corners);

// The axis-aligned box of a quadrilateral (x, y of its top-left corner, width, height).
cv::Rect2d quad_bounds(const std::array<cv::Point2d, 4>& q);

// The largest distance between corresponding corners (the benchmarks' and tests' corner error).
double worst_corner_distance(const std::array<cv::Point2d, 4>& a,
                             const std::array<cv::Point2d, 4>& b);

// kPassed, or the first gate that fails. `template_aspect` = template width / height (pixels).
GateResult check_quadrilateral(const std::array<cv::Point2d, 4>& corners, cv::Size image,
                               double template_aspect, const GateConfig& gates);

}  // namespace labmm::core::vision
