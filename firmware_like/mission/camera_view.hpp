#pragma once
// Where the wrist camera should be to look at a point: on the side of the arm's base, at a
// stand-off distance, elevated by `elevation_rad` above the horizontal, its optical axis (z) on
// the point and its x axis as close to `x_hint` as the axis allows. A straight-down view of an
// object on the lab table at a useful stand-off is beyond a UR5e's reach (the wrist point would
// be ~0.9 m from the shoulder); an oblique view from the base side keeps it near 0.7 m.
#include <algorithm>
#include <cmath>

#include "labmm/core/robot/types.hpp"

namespace labmm::firmware::mission {

inline core::robot::Pose look_at_camera(const Eigen::Vector3d& target, double stand_off_m,
                                        double elevation_rad, const Eigen::Vector3d& x_hint) {
  Eigen::Vector3d h(target.x(), target.y(), 0.0);  // horizontal, from the arm's base out
  if (h.norm() < 1e-6) h = Eigen::Vector3d::UnitX();
  h.normalize();
  const Eigen::Vector3d c =
      target + stand_off_m * (std::sin(elevation_rad) * Eigen::Vector3d::UnitZ() -
                              std::cos(elevation_rad) * h);
  const Eigen::Vector3d z = (target - c).normalized();
  Eigen::Vector3d x = x_hint - x_hint.dot(z) * z;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitZ().cross(z);
  x.normalize();
  core::robot::Pose T = core::robot::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = c;
  return T;
}

}  // namespace labmm::firmware::mission
