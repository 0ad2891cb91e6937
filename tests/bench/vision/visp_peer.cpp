#include "visp_peer.hpp"

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpPoint.h>
#include <visp3/vision/vpPose.h>

#include <vector>

namespace labmm::bench {

bool visp_planar_pose(const cv::Mat& depth_mm, const std::array<cv::Point2d, 4>& corners,
                      const std::array<cv::Point2d, 4>& corners_m,
                      const core::vision::CameraIntrinsics& camera, core::vision::ObjectPose& out) {
  vpImage<float> depth(static_cast<unsigned int>(depth_mm.rows),
                       static_cast<unsigned int>(depth_mm.cols));
  for (int v = 0; v < depth_mm.rows; ++v) {
    const auto* row = depth_mm.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_mm.cols; ++u) {
      depth[static_cast<unsigned int>(v)][static_cast<unsigned int>(u)] =
          static_cast<float>(row[u]) * 0.001F;
    }
  }
  std::vector<vpImagePoint> ip;
  std::vector<vpPoint> op;
  for (std::size_t i = 0; i < 4; ++i) {
    ip.emplace_back(corners[i].y, corners[i].x);
    op.emplace_back(corners_m[i].x, corners_m[i].y, 0.0);
  }
  const vpCameraParameters cam(camera.fx_px, camera.fy_px, camera.cx_px, camera.cy_px);
  vpHomogeneousMatrix c_m_o;
  if (!vpPose::computePlanarObjectPoseFromRGBD(depth, ip, cam, op, c_m_o)) {
    return false;
  }
  for (unsigned int r = 0; r < 3; ++r) {
    for (unsigned int c = 0; c < 3; ++c) {
      out.r(static_cast<int>(r), static_cast<int>(c)) = c_m_o[r][c];
    }
    out.t_m[static_cast<int>(r)] = c_m_o[r][3];
  }
  return true;
}

}  // namespace labmm::bench
