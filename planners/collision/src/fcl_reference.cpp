#include "labmm/planners/collision/fcl_reference.hpp"

#include "fcl_shapes.hpp"

namespace labmm::planners::collision {

double fcl_capsule_box_distance(const Capsule& capsule, const Eigen::Isometry3d& T_world_box,
                                const Eigen::Vector3d& half_extents_m) {
  const fcl::Capsuled cap = detail::capsule_shape(capsule, 0.0);
  const fcl::Boxd box(2.0 * half_extents_m);
  fcl::DistanceResultd result;
  fcl::distance(&cap, detail::capsule_transform(capsule), &box, fcl::Transform3d(T_world_box),
                detail::distance_request(), result);
  return result.min_distance;
}

bool fcl_capsule_box_collide(const Capsule& capsule, const Eigen::Isometry3d& T_world_box,
                             const Eigen::Vector3d& half_extents_m) {
  const fcl::Capsuled cap = detail::capsule_shape(capsule, 0.0);
  const fcl::Boxd box(2.0 * half_extents_m);
  fcl::CollisionResultd result;
  fcl::collide(&cap, detail::capsule_transform(capsule), &box, fcl::Transform3d(T_world_box),
               detail::collision_request(), result);
  return result.isCollision();
}

}  // namespace labmm::planners::collision
