#pragma once
// The sim tests' camera placement: a camera at `eye` looking at `target` (optical frame: z
// forward, y down-ish), turned by `roll` about its z.
#include <Eigen/Geometry>

namespace labmm::test::sim {

inline Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                 double roll) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitX()).normalized();
  if (!x.allFinite()) {
    x = z.cross(Eigen::Vector3d::UnitY()).normalized();  // looking along x
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = z.cross(x);
  t.linear().col(2) = z;
  t.linear() = t.linear() * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = eye;
  return t;
}

}  // namespace labmm::test::sim
