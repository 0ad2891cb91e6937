#include "labmm/planners/collision/arm_collision_checker.hpp"

#include <algorithm>
#include <limits>

#include "labmm/planners/collision/primitive_distance.hpp"

namespace labmm::planners::collision {

ArmCollisionChecker::ArmCollisionChecker(const CollisionWorld& world, const ArmCapsuleModel& model,
                                         const LinkFrameSource& kinematics,
                                         CollisionCheckerConfig config)
    : world_(&world), model_(&model), kinematics_(&kinematics), config_(config) {
  // Distal capsules (the tool, the wrists) meet the scene far more often than the shoulder, so
  // testing them first ends most colliding queries after one or two capsules.
  for (int i = model.capsule_count() - 1; i >= 0; --i) {
    if (model.capsule(i).check_world) {
      world_order_[static_cast<std::size_t>(world_count_++)] = i;
    }
  }
}

void ArmCollisionChecker::place(const JointVector& q_rad) {
  kinematics_->link_frames(q_rad, frames_);
  model_->place(frames_, caps_.data());
}

bool ArmCollisionChecker::is_valid(const JointVector& q_rad) {
  ++state_checks_;
  place(q_rad);
  for (int k = 0; k < world_count_; ++k) {
    if (world_->capsule_collides(caps_[static_cast<std::size_t>(world_order_[k])],
                                 config_.world_margin_m)) {
      return false;
    }
  }
  for (const auto& [i, j] : model_->self_pairs()) {
    const Capsule& a = caps_[static_cast<std::size_t>(i)];
    const Capsule& b = caps_[static_cast<std::size_t>(j)];
    const double reach = a.radius_m + b.radius_m + config_.self_margin_m;
    // Cheap reject first: the bounding spheres of the two segments.
    const double ra = 0.5 * (a.b - a.a).norm();
    const double rb = 0.5 * (b.b - b.a).norm();
    if ((0.5 * (a.a + a.b - b.a - b.b)).norm() > ra + rb + reach) {
      continue;
    }
    if (segment_segment_distance(a.a, a.b, b.a, b.b) <= reach) {
      return false;
    }
  }
  return true;
}

CollisionReport ArmCollisionChecker::report(const JointVector& q_rad) {
  place(q_rad);
  CollisionReport r;
  for (int k = 0; k < world_count_; ++k) {
    const int i = world_order_[k];
    const Capsule& c = caps_[static_cast<std::size_t>(i)];
    if (world_->capsule_collides(c, config_.world_margin_m)) {
      r.collision = true;
      r.capsule = i;
      world_->capsule_distance(c, &r.object);
      return r;
    }
  }
  for (const auto& [i, j] : model_->self_pairs()) {
    const Capsule& a = caps_[static_cast<std::size_t>(i)];
    const Capsule& b = caps_[static_cast<std::size_t>(j)];
    if (segment_segment_distance(a.a, a.b, b.a, b.b) <=
        a.radius_m + b.radius_m + config_.self_margin_m) {
      r.collision = true;
      r.capsule = i;
      r.other_capsule = j;
      return r;
    }
  }
  return r;
}

double ArmCollisionChecker::clearance(const JointVector& q_rad) {
  place(q_rad);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < world_count_; ++k) {
    best =
        std::min(best, world_->capsule_distance(caps_[static_cast<std::size_t>(world_order_[k])]));
  }
  for (const auto& [i, j] : model_->self_pairs()) {
    const Capsule& a = caps_[static_cast<std::size_t>(i)];
    const Capsule& b = caps_[static_cast<std::size_t>(j)];
    best = std::min(best, std::max(0.0, segment_segment_distance(a.a, a.b, b.a, b.b) - a.radius_m -
                                            b.radius_m));
  }
  return best;
}

}  // namespace labmm::planners::collision
