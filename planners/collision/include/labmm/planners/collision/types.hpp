#pragma once
// Value types shared by the collision model. They are Eigen fixed-size types identical to
// core/robot's Joints and LinkFrames, so the robot model plugs in without conversions.
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace labmm::planners::collision {

inline constexpr int kArmDof = 6;

// Joint angles of the arm (rad), joint 1 first.
using JointVector = Eigen::Matrix<double, kArmDof, 1>;

// T_world_frame_i for i = 0..6: frame 0 the arm's DH base, frame 6 the flange.
using LinkFrames = std::array<Eigen::Isometry3d, kArmDof + 1>;

// A capsule: every point within radius_m of the segment a..b (metres, world frame).
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

// An axis-aligned bounding box (world frame).
struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();

  bool overlaps(const Aabb& o) const {
    return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
  }
};

inline Aabb aabb_of(const Capsule& c, double margin_m) {
  const double r = c.radius_m + margin_m;
  return {c.a.cwiseMin(c.b).array() - r, c.a.cwiseMax(c.b).array() + r};
}

}  // namespace labmm::planners::collision
