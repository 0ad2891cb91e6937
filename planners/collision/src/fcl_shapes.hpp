#pragma once
// FCL conversions shared by the .cpp files of this module (private header: FCL never appears in
// the public include tree).
#include <fcl/fcl.h>

#include "labmm/planners/collision/types.hpp"

namespace labmm::planners::collision::detail {

// FCL capsules are centred on their frame's origin along its z axis: the pose that puts one on
// segment a..b.
inline fcl::Transform3d capsule_transform(const Capsule& c) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = 0.5 * (c.a + c.b);
  const Eigen::Vector3d axis = c.b - c.a;
  if (axis.norm() > 1e-12) {
    tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized())
                      .toRotationMatrix();
  }
  return tf;
}

inline fcl::Capsuled capsule_shape(const Capsule& c, double margin_m) {
  return fcl::Capsuled(c.radius_m + margin_m, (c.b - c.a).norm());
}

inline fcl::CollisionRequestd collision_request() {
  fcl::CollisionRequestd request;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  return request;
}

// FCL's own GJK for distances: libccd's allocates its two support objects for every
// capsule-triangle pair (~300 heap calls per arm query on the flask), FCL's keeps them on the
// stack.
inline fcl::DistanceRequestd distance_request() {
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  request.enable_nearest_points = false;
  return request;
}

}  // namespace labmm::planners::collision::detail
