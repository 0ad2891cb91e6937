#include "labmm/core/vision/object_pose.hpp"

#include <algorithm>
#include <cmath>

namespace labmm::core::vision {

namespace {
constexpr double kRadToDeg = 57.29577951308232;
}

std::array<double, 4> ObjectPose::quaternion_xyzw() const {
  // Shepperd's method: pick the largest of the four squared components for stability.
  const cv::Matx33d& m = r;
  const double tr = m(0, 0) + m(1, 1) + m(2, 2);
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 0.0;
  if (tr > 0.0) {
    const double s = std::sqrt(tr + 1.0) * 2.0;
    w = 0.25 * s;
    x = (m(2, 1) - m(1, 2)) / s;
    y = (m(0, 2) - m(2, 0)) / s;
    z = (m(1, 0) - m(0, 1)) / s;
  } else if (m(0, 0) > m(1, 1) && m(0, 0) > m(2, 2)) {
    const double s = std::sqrt(1.0 + m(0, 0) - m(1, 1) - m(2, 2)) * 2.0;
    w = (m(2, 1) - m(1, 2)) / s;
    x = 0.25 * s;
    y = (m(0, 1) + m(1, 0)) / s;
    z = (m(0, 2) + m(2, 0)) / s;
  } else if (m(1, 1) > m(2, 2)) {
    const double s = std::sqrt(1.0 + m(1, 1) - m(0, 0) - m(2, 2)) * 2.0;
    w = (m(0, 2) - m(2, 0)) / s;
    x = (m(0, 1) + m(1, 0)) / s;
    y = 0.25 * s;
    z = (m(1, 2) + m(2, 1)) / s;
  } else {
    const double s = std::sqrt(1.0 + m(2, 2) - m(0, 0) - m(1, 1)) * 2.0;
    w = (m(1, 0) - m(0, 1)) / s;
    x = (m(0, 2) + m(2, 0)) / s;
    y = (m(1, 2) + m(2, 1)) / s;
    z = 0.25 * s;
  }
  if (w < 0.0) {  // one canonical sign, so outputs compare
    x = -x;
    y = -y;
    z = -z;
    w = -w;
  }
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  return {x / n, y / n, z / n, w / n};
}

std::array<double, 3> ObjectPose::rpy_deg() const {
  const cv::Matx33d& m = r;
  const double pitch = std::asin(std::clamp(-m(2, 0), -1.0, 1.0));
  double roll = 0.0;
  double yaw = 0.0;
  if (std::abs(m(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(m(2, 1), m(2, 2));
    yaw = std::atan2(m(1, 0), m(0, 0));
  } else {  // gimbal lock: put all of the remaining rotation in yaw
    yaw = std::atan2(-m(0, 1), m(1, 1));
  }
  return {roll * kRadToDeg, pitch * kRadToDeg, yaw * kRadToDeg};
}

std::array<double, 3> ObjectPose::source_euler_deg() const {
  // i = first column, j = second column of R (the source's R = [i j k]).
  const double phi = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double theta = std::atan(r(2, 1));
  const double psi = std::atan2(r(1, 0), r(0, 0));
  return {phi * kRadToDeg, theta * kRadToDeg, psi * kRadToDeg};
}

std::array<double, 16> ObjectPose::matrix_row_major() const {
  return {r(0, 0), r(0, 1), r(0, 2), t_m[0], r(1, 0), r(1, 1), r(1, 2), t_m[1],
          r(2, 0), r(2, 1), r(2, 2), t_m[2], 0.0,     0.0,     0.0,     1.0};
}

double rotation_error_deg(const cv::Matx33d& a, const cv::Matx33d& b) {
  const cv::Matx33d d = a.t() * b;
  const double c = std::clamp((d(0, 0) + d(1, 1) + d(2, 2) - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c) * kRadToDeg;
}

cv::Matx33d nearest_rotation(const cv::Matx33d& m) {
  cv::Matx33d u;
  cv::Matx33d vt;
  cv::Matx31d w;
  cv::SVD::compute(m, w, u, vt);
  cv::Matx33d r = u * vt;
  if (cv::determinant(r) < 0.0) {
    cv::Matx33d flip = cv::Matx33d::eye();
    flip(2, 2) = -1.0;
    r = u * flip * vt;
  }
  return r;
}

}  // namespace labmm::core::vision
