#pragma once
// Exact distances between the primitives the arm model is made of. These are the checks the
// planner relies on; FCL 0.7's capsule-to-box distance() is wrong by up to ~30 mm in rare poses
// (issue 8), so capsule-box clearance never comes from it.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace labmm::planners::collision {

// Distance between segments p0..p1 and q0..q1 (0 when they intersect).
double segment_segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

// Distance from a point to a box (0 inside); the point and the box in the box frame, the box
// centred at the origin with half extents h.
double point_box_distance_local(const Eigen::Vector3d& p, const Eigen::Vector3d& h);

// Distance from segment a..b to the box centred at the origin with half extents h, both in the
// box frame (0 when the segment touches or enters the box). Exact: the squared distance along
// the segment is a convex piecewise quadratic whose pieces change only where a coordinate crosses
// a face plane, so it is minimised in closed form on each piece.
double segment_box_distance_local(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& h);

// The same with the box at T_world_box.
double segment_box_distance(const Eigen::Vector3d& a_world, const Eigen::Vector3d& b_world,
                            const Eigen::Isometry3d& T_world_box, const Eigen::Vector3d& h);

}  // namespace labmm::planners::collision
