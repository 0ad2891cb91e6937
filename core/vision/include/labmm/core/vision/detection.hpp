#pragma once
// One detection of a planar template in a frame: what every output (CLI, topic, benchmark) shows.
#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/detector_config.hpp"
#include "labmm/core/vision/object_pose.hpp"

namespace labmm::core::vision {

enum class GateResult : std::uint8_t {
  kPassed,
  kTooFewMatches,
  kTooFewInliers,
  kLowInlierRatio,
  kDegenerateHomography,
  kNotConvex,
  kMirrored,
  kImplausibleSize,
  kImplausibleAspect,
  kRefinementFailed,
  kLowCorrelation,
};

const char* to_string(GateResult g);

struct Detection {
  bool detected = false;
  GateResult gate = GateResult::kTooFewMatches;  // why not detected (kPassed when detected)
  int template_index = -1;
  cv::Matx33d h = cv::Matx33d::eye();    // template pixels → image pixels
  std::array<cv::Point2d, 4> corners{};  // template corners, in the order of PlanarTemplate
  int matches = 0;                       // after the ratio test and the match filter
  int inliers = 0;                       // coarse inliers, or refined points when refined
  double inlier_ratio = 0.0;
  double ncc = 0.0;
  double confidence = 0.0;  // 0..1
  bool has_pose = false;
  PoseMethod pose_method = PoseMethod::kAuto;  // the method that produced `pose`
  ObjectPose pose;
  double depth_scale = 1.0;  // (b): depth scale against the metric template
  // Template pixel ↔ image pixel pairs that support h (the refined points, or the coarse inliers).
  std::vector<cv::Point2f> template_points;
  std::vector<cv::Point2f> image_points;
};

}  // namespace labmm::core::vision
