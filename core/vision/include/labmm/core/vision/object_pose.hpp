#pragma once
// A pose of the object frame in the camera optical frame, with the orientation in the three
// forms the outputs use. The object frame is the source's: origin at the template's centre,
// x toward the middle of its right edge, y toward the middle of its top edge, z = x × y.
#include <array>

#include <opencv2/core.hpp>

namespace labmm::core::vision {

struct ObjectPose {
  cv::Matx33d r = cv::Matx33d::eye();  // columns: object x, y, z axes in camera coordinates
  cv::Vec3d t_m{0.0, 0.0, 0.0};        // object origin in camera coordinates

  std::array<double, 4> quaternion_xyzw() const;
  // roll, pitch, yaw with R = Rz(yaw)·Ry(pitch)·Rx(roll), degrees.
  std::array<double, 3> rpy_deg() const;
  // The source's angles: θ = atan(j_z), φ = asin(−i_z), ψ = atan2(i_y, i_x), degrees, in the
  // order (φ, θ, ψ). (The source writes tan⁻¹(j_z); it is kept literally.)
  std::array<double, 3> source_euler_deg() const;
  // 16 numbers, row-major 4×4.
  std::array<double, 16> matrix_row_major() const;
};

// Angle of the relative rotation a⁻¹·b, degrees.
double rotation_error_deg(const cv::Matx33d& a, const cv::Matx33d& b);
// The nearest rotation (SVD projection, det +1).
cv::Matx33d nearest_rotation(const cv::Matx33d& m);

}  // namespace labmm::core::vision
