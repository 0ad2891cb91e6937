#pragma once
// Pinhole intrinsics of the colour image (depth aligned to it). Defaults: the wrist D435-class
// camera at 640×480 (shared/specs/robot_facts.md).
#include <opencv2/core.hpp>

namespace labmm::core::vision {

struct CameraIntrinsics {
  double fx_px = 615.0;
  double fy_px = 615.0;
  double cx_px = 320.0;
  double cy_px = 240.0;
  int width_px = 640;
  int height_px = 480;

  cv::Matx33d k() const { return {fx_px, 0.0, cx_px, 0.0, fy_px, cy_px, 0.0, 0.0, 1.0}; }
  // The ray through pixel (u, v) with z = 1.
  cv::Vec3d ray(double u_px, double v_px) const {
    return {(u_px - cx_px) / fx_px, (v_px - cy_px) / fy_px, 1.0};
  }
  bool valid() const { return fx_px > 0.0 && fy_px > 0.0 && width_px > 0 && height_px > 0; }
};

}  // namespace labmm::core::vision
