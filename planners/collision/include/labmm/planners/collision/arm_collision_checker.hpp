#pragma once
// Is the arm at q free of the scene and of itself? Capsules are placed from the link frames,
// tested against the world (AABB broad phase, then the exact narrow phase) and pairwise for
// self-collision (non-adjacent links). Not thread-safe (counters).
// Heap use per query (tests/unit/planners/arm_collision_alloc_test.cpp): is_valid() none.
// clearance() and report() call FCL's capsule-to-mesh distance, which fits a bounding volume to
// the capsule with a std::vector (two heap calls per capsule-mesh pair): keep them off cyclic
// paths; the grasp selector's clearance is planners/grasp's SceneClearance, which does not.
#include <array>
#include <cstdint>

#include "labmm/planners/collision/arm_capsule_model.hpp"
#include "labmm/planners/collision/collision_world.hpp"
#include "labmm/planners/collision/link_frame_source.hpp"

namespace labmm::planners::collision {

struct CollisionCheckerConfig {
  double world_margin_m = 0.01;  // padding on every capsule against the scene
  double self_margin_m = 0.0;    // padding between the arm's own capsules
};

struct CollisionReport {
  bool collision = false;
  int capsule = -1;        // the first capsule found in collision
  int other_capsule = -1;  // self-collision partner, or -1
  int object = -1;         // scene object index for a world collision, or -1
};

class ArmCollisionChecker {
 public:
  ArmCollisionChecker(const CollisionWorld& world, const ArmCapsuleModel& model,
                      const LinkFrameSource& kinematics, CollisionCheckerConfig config = {});

  // True when q is collision-free. Every call counts as one state check.
  bool is_valid(const JointVector& q_rad);

  // Which capsule hit what (for messages); does not count as a state check.
  CollisionReport report(const JointVector& q_rad);

  // Smallest distance between the arm and the scene or between non-adjacent capsules (m, 0 when
  // in contact), with no margins applied.
  double clearance(const JointVector& q_rad);

  std::uint64_t state_checks() const { return state_checks_; }
  void reset_counters() { state_checks_ = 0; }

  const CollisionWorld& world() const { return *world_; }
  const ArmCapsuleModel& model() const { return *model_; }
  const CollisionCheckerConfig& config() const { return config_; }

  // The capsules of the last query (world frame).
  const std::array<Capsule, ArmCapsuleModel::kMaxCapsules>& capsules() const { return caps_; }

 private:
  void place(const JointVector& q_rad);

  const CollisionWorld* world_;
  const ArmCapsuleModel* model_;
  const LinkFrameSource* kinematics_;
  CollisionCheckerConfig config_;
  LinkFrames frames_{};
  std::array<Capsule, ArmCapsuleModel::kMaxCapsules> caps_{};
  std::array<int, ArmCapsuleModel::kMaxCapsules> world_order_{};  // distal capsules first
  int world_count_ = 0;
  std::uint64_t state_checks_ = 0;
};

}  // namespace labmm::planners::collision
