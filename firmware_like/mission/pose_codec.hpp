#pragma once
// Poses on topics are 16 numbers row-major (messages carry no Eigen); these convert both ways.
#include <array>

#include "labmm/core/robot/types.hpp"

namespace labmm::firmware::mission {

inline std::array<double, 16> to_row_major(const core::robot::Pose& T) {
  std::array<double, 16> out{};
  const Eigen::Matrix4d& m = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[static_cast<std::size_t>(r * 4 + c)] = m(r, c);
  return out;
}

inline core::robot::Pose from_row_major(const std::array<double, 16>& a) {
  core::robot::Pose T = core::robot::Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = a[static_cast<std::size_t>(r * 4 + c)];
  return T;
}

inline core::robot::Joints to_joints(const std::array<double, 6>& a) {
  core::robot::Joints q;
  for (int i = 0; i < 6; ++i) q[i] = a[static_cast<std::size_t>(i)];
  return q;
}

inline std::array<double, 6> to_array(const core::robot::Joints& q) {
  std::array<double, 6> a{};
  for (int i = 0; i < 6; ++i) a[static_cast<std::size_t>(i)] = q[i];
  return a;
}

}  // namespace labmm::firmware::mission
