#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "labmm/core/vision/pose_estimators.hpp"

namespace labmm::core::vision {

namespace {

// The source lifts each point with "the aligned RGB-D data". Read literally (the one depth
// pixel under the point) P_x and P_y sit on the cover's edge and half the time read the
// background, so this takes the median of the valid depths in a 5×5 window restricted to pixels
// that the homography puts on the cover. Occlusion of a point still breaks it, as in the source.
bool lift(const PoseInput& in, double u, double v, cv::Vec3d& p) {
  const cv::Vec3d q = in.h * cv::Vec3d(u, v, 1.0);
  const double x = q[0] / q[2];
  const double y = q[1] / q[2];
  const int ix = static_cast<int>(std::lround(x));
  const int iy = static_cast<int>(std::lround(y));
  const cv::Matx33d hinv = in.h.inv();
  const double tw = in.tpl->width_px();
  const double th = in.tpl->height_px();
  std::array<std::uint16_t, 25> vals{};
  std::size_t n = 0;
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) {
      const int px = ix + dx;
      const int py = iy + dy;
      if (px < 0 || py < 0 || px >= in.depth.cols || py >= in.depth.rows) {
        continue;
      }
      const std::uint16_t d = in.depth.at<std::uint16_t>(py, px);
      const cv::Vec3d t = hinv * cv::Vec3d(px, py, 1.0);
      const double a = t[0] / t[2];
      const double b = t[1] / t[2];
      if (d == 0 || a < 0.0 || b < 0.0 || a > tw - 1.0 || b > th - 1.0) {
        continue;
      }
      vals[n++] = d;
    }
  }
  if (n == 0) {
    return false;
  }
  std::nth_element(vals.begin(), vals.begin() + static_cast<std::ptrdiff_t>(n / 2),
                   vals.begin() + static_cast<std::ptrdiff_t>(n));
  p = in.camera.ray(x, y) * (vals[n / 2] * in.depth_unit_m);
  return true;
}

}  // namespace

bool estimate_pose_three_point(const PoseInput& in, ObjectPose& out) {
  if (in.depth.empty() || in.tpl == nullptr) {
    return false;
  }
  const double w = in.tpl->width_px();
  const double h = in.tpl->height_px();
  cv::Vec3d pc;
  cv::Vec3d px;
  cv::Vec3d py;
  if (!lift(in, w / 2, h / 2, pc) || !lift(in, w, h / 2, px) || !lift(in, w / 2, 0.0, py)) {
    return false;
  }
  const cv::Vec3d x = px - pc;
  const cv::Vec3d y = py - pc;
  const cv::Vec3d k = x.cross(y);
  if (cv::norm(x) < 1e-9 || cv::norm(y) < 1e-9 || cv::norm(k) < 1e-12) {
    return false;
  }
  const cv::Vec3d i = x / cv::norm(x);
  const cv::Vec3d j = y / cv::norm(y);
  const cv::Vec3d kk = k / cv::norm(k);
  // The source's R = [i j k] is not exactly orthonormal (i and j come from two noisy
  // measurements); project it to the nearest rotation so quaternions and errors are defined.
  const cv::Matx33d r(i[0], j[0], kk[0], i[1], j[1], kk[1], i[2], j[2], kk[2]);
  out.r = nearest_rotation(r);
  out.t_m = pc;
  return true;
}

}  // namespace labmm::core::vision
