#pragma once
// The static scene prepared for queries: an AABB per object (broad phase), then an exact test of
// our own for boxes and FCL's GJK (libccd) for meshes (narrow phase). FCL stays in the .cpp.
//
// Not thread-safe: the statistics are plain counters. Each planner owns its world.
#include <cstdint>
#include <memory>
#include <string>

#include "labmm/planners/collision/scene.hpp"
#include "labmm/planners/collision/types.hpp"

namespace labmm::planners::collision {

struct CollisionWorldStats {
  std::uint64_t capsule_queries = 0;  // capsule_collides() calls
  std::uint64_t aabb_tests = 0;       // broad-phase tests
  std::uint64_t narrow_box = 0;       // exact capsule-box tests after an AABB overlap
  std::uint64_t narrow_mesh = 0;      // FCL capsule-mesh tests after an AABB overlap
};

class CollisionWorld {
 public:
  explicit CollisionWorld(const Scene& scene);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // True when the capsule, inflated by margin_m, touches or enters any object.
  bool capsule_collides(const Capsule& capsule, double margin_m) const;

  // Distance from the capsule's surface to the nearest object (0 when they touch or overlap);
  // +infinity for an empty scene. `nearest` receives that object's index when not null.
  double capsule_distance(const Capsule& capsule, int* nearest = nullptr) const;

  int object_count() const;
  const std::string& object_name(int index) const;
  const Aabb& object_aabb(int index) const;

  const CollisionWorldStats& stats() const { return stats_; }
  void reset_stats() { stats_ = {}; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  mutable CollisionWorldStats stats_;
};

}  // namespace labmm::planners::collision
