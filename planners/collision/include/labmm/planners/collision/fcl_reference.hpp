#pragma once
// FCL's own answers for a capsule against a box, kept as a reference to measure against (tests
// and the benchmark): FCL 0.7's capsule-box distance() is occasionally wrong by centimetres, so
// the model uses segment_box_distance() instead; FCL's boolean collide() is the cross-check.
#include "labmm/planners/collision/types.hpp"

namespace labmm::planners::collision {

// fcl::distance() between the capsule and the box (GJK with libccd). Negative or 0 when FCL
// reports contact.
double fcl_capsule_box_distance(const Capsule& capsule, const Eigen::Isometry3d& T_world_box,
                                const Eigen::Vector3d& half_extents_m);

// fcl::collide() between the capsule and the box (GJK with libccd).
bool fcl_capsule_box_collide(const Capsule& capsule, const Eigen::Isometry3d& T_world_box,
                             const Eigen::Vector3d& half_extents_m);

}  // namespace labmm::planners::collision
