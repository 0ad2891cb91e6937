#pragma once
// ViSP's planar RGB-D pose (vpPose::computePlanarObjectPoseFromRGBD), fed labmm's corners: the
// benchmark's pose peer. Only built when ViSP is found.
#include <array>

#include <opencv2/core.hpp>

#include "labmm/core/vision/camera_intrinsics.hpp"
#include "labmm/core/vision/object_pose.hpp"

namespace labmm::bench {

// corners: the template corners in the image (PlanarTemplate order); corners_m: the same
// corners in the object frame (metres, z = 0).
bool visp_planar_pose(const cv::Mat& depth_mm, const std::array<cv::Point2d, 4>& corners,
                      const std::array<cv::Point2d, 4>& corners_m,
                      const core::vision::CameraIntrinsics& camera, core::vision::ObjectPose& out);

}  // namespace labmm::bench
