#pragma once
// The three pose estimators of a detected planar template (issue 4): (a) the source's 3-point
// method, (b) depth plane + ray intersection + 3-D–3-D alignment, (c) IPPE on the inliers.
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/camera_intrinsics.hpp"
#include "labmm/core/vision/object_pose.hpp"
#include "labmm/core/vision/planar_template.hpp"
#include "labmm/core/vision/seeded_rng.hpp"

namespace labmm::core::vision {

struct PoseInput {
  const PlanarTemplate* tpl = nullptr;
  CameraIntrinsics camera;
  cv::Matx33d h = cv::Matx33d::eye();                         // template pixels → image pixels
  const std::vector<cv::Point2f>* template_points = nullptr;  // inlier pairs
  const std::vector<cv::Point2f>* image_points = nullptr;
  cv::Mat depth;  // CV_16U aligned to the image, or empty
  double depth_unit_m = 0.001;
};

// (a) P_c = (w/2, h/2), P_x = (w, h/2), P_y = (w/2, 0) mapped by h, lifted with the depth
// pixel under each; i = x/|x|, j = y/|y|, k = i × j. False when a pixel has no depth.
bool estimate_pose_three_point(const PoseInput& in, ObjectPose& out);

struct DepthPlaneResult {
  bool ok = false;
  int samples = 0;  // valid depth pixels inside the quadrilateral
  int plane_inliers = 0;
  double depth_scale = 1.0;  // measured/metric: the depth's scale error against the template
  double rms_m = 0.0;        // plane residual of the inliers
};

// (b) Robust plane fit (seeded RANSAC, then iterated least squares with a MAD threshold) to the
// depth inside the quadrilateral, the inlier image points' rays intersected with it, and a
// similarity alignment (Umeyama) of the metric template points to those 3-D points. The scale
// of the alignment is the depth's scale error; the translation is divided by it, so a depth
// camera's ±2 % scale bias does not reach the pose and the distance comes from the metric size.
DepthPlaneResult estimate_pose_depth_plane(const PoseInput& in, SeededRng& rng, int min_samples,
                                           ObjectPose& out);

// (c) solvePnP(SOLVEPNP_IPPE) on the inliers in metric template coordinates, then LM refinement.
bool estimate_pose_ippe(const PoseInput& in, ObjectPose& out);

}  // namespace labmm::core::vision
