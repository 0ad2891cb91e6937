#pragma once
// The grasp's clearance from planners/collision's model: the same capsules (arm, Hand-E body and
// fingers, wrist camera) and the same collision::Scene the motion planner plans in, with two
// differences that a grasp needs and ArmCollisionChecker::clearance() does not make:
//   - the fingers are not tested against the object's support (the table the object stands on):
//     they reach down around the object, millimetres above it, by design. Everything else is
//     tested against the support (the gripper body, the camera, the wrists), and the fingers
//     against every other object (a finger in the balance next to the object is a collision);
//   - the answer is bounded: a constraint ≥ a few mm only needs the distance below reach_m, so
//     capsules and objects that cannot be closer than the best distance so far are not tested
//     (AABB gap against each object, bounding spheres between capsules). Between 0 and reach_m
//     the value is exactly ArmCollisionChecker's (tested); above it, reach_m;
//   - it is signed: in contact it is minus the deepest penetration (boxes: how deep the capsule
//     goes in; the arm's own capsules: their overlap; meshes: 0, FCL's answer), so that COBYLA
//     started in a collision has a slope to climb out along.
// Self-clearance (non-adjacent capsules, as in the checker) is included, credited with the
// margin (self_credit_m: between its own capsules the arm only has to avoid contact).
//
// FCL allocates inside distance() (bound vertices, GJK objects): a query that reaches the
// narrow phase of a mesh object allocates there (stats().mesh_tests counts them); boxes and the
// arm's own capsules never do.
//
// Boxes are measured with planners/collision's segment-box distance (the checker's own narrow
// phase, same arithmetic); each mesh object gets a CollisionWorld of its own, whose FCL distance
// is the checker's. Queries do not allocate (but see FCL below); not thread-safe (the last
// query's witness and the counters).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "labmm/planners/collision/arm_capsule_model.hpp"
#include "labmm/planners/collision/collision_world.hpp"
#include "labmm/planners/collision/link_frame_source.hpp"
#include "labmm/planners/collision/scene.hpp"
#include "labmm/planners/grasp/clearance_model.hpp"

namespace labmm::planners::grasp {

struct SceneClearanceConfig {
  double reach_m = 0.05;  // distances beyond are reported as reach_m (10× the 5 mm margin)
  // The support: the highest object touched (within support_slack_m) by the vertical segment
  // from support_slack_m above the object frame's origin down to support_depth_m below it. An
  // object around the origin counts (a vial in a rack: the fingers reach into the rack).
  double support_depth_m = 0.15;
  double support_slack_m = 0.005;
  bool self_collision = true;
  // The arm's own capsules are held to contact only, as the planner's checker holds them
  // (CollisionCheckerConfig::self_margin_m = 0): some non-adjacent capsules sit within a
  // centimetre of each other by construction (wrist_1–wrist_3 9.7 mm at every q, wrist_1–camera
  // 7.4 mm and base–upper_arm 3 mm at worst, sampled), so a scene margin on them would reject
  // sound configurations. Self distances are reported plus this credit while apart: keep it
  // equal to the selector's Constraints::min_clearance_m (with 0, max(0, clearance) is exactly
  // ArmCollisionChecker::clearance()).
  double self_credit_m = 0.005;
};

// What the last query's distance was measured between.
struct ClearanceWitness {
  double distance_m = 0.0;
  int capsule = -1;        // ArmCapsuleModel index
  int object = -1;         // scene object index, or -1
  int other_capsule = -1;  // self-clearance partner, or -1
};

struct SceneClearanceStats {
  std::uint64_t queries = 0;
  std::uint64_t object_tests = 0;  // exact capsule-object distances (after the AABB cull)
  std::uint64_t mesh_tests = 0;    // of which FCL meshes
  std::uint64_t self_tests = 0;    // exact segment-segment distances
};

class SceneClearance final : public ClearanceModel {
 public:
  // The arm model is copied; kinematics must outlive this object (core/robot's FK through
  // collision::RobotLinkFrames, the same as the planner's checker). Capsules whose name starts
  // with "finger" are the contact capsules.
  SceneClearance(const collision::Scene& scene, const collision::ArmCapsuleModel& arm,
                 const collision::LinkFrameSource& kinematics,
                 const SceneClearanceConfig& config = {});
  ~SceneClearance() override;
  SceneClearance(const SceneClearance&) = delete;
  SceneClearance& operator=(const SceneClearance&) = delete;

  // Finds the object's support (support_object(), -1 when there is none). Allocation-free.
  void set_object(const core::robot::Pose& T_base_object) override;
  // Sets the support by hand (-1: none, every pair tested as ArmCollisionChecker does).
  void set_support(int object_index) { support_ = object_index; }
  int support_object() const { return support_; }

  // Bounded clearance: min(reach_m, the signed clearance with the support exemption).
  double clearance_m(const core::robot::Joints& q_rad) override;
  // The same without the bound (reports, independent checks).
  double exact_clearance_m(const core::robot::Joints& q_rad);

  const ClearanceWitness& witness() const { return witness_; }
  const SceneClearanceStats& stats() const { return stats_; }
  void reset_stats() { stats_ = {}; }

  bool is_contact_capsule(int capsule) const { return contact_[static_cast<std::size_t>(capsule)]; }
  void set_contact_capsule(int capsule, bool contact) {
    contact_[static_cast<std::size_t>(capsule)] = contact;
  }
  int object_count() const { return static_cast<int>(objects_.size()); }
  const std::string& object_name(int index) const;
  const collision::ArmCapsuleModel& arm() const { return arm_; }
  const SceneClearanceConfig& config() const { return config_; }

 private:
  double query(const core::robot::Joints& q_rad, double reach_m);
  // Signed distance between capsule c and object o.
  double object_distance(int o, const collision::Capsule& c);

  struct Box {
    bool is_box = false;
    Eigen::Matrix3d R_box_world = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p_world_box = Eigen::Vector3d::Zero();
    Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  };

  std::vector<collision::CollisionWorld> objects_;  // one world per scene object
  std::vector<collision::Aabb> aabbs_;
  std::vector<Box> boxes_;
  std::vector<int> near_;  // per query: the objects near the arm's AABB
  struct SelfPair {
    int i = 0;
    int j = 0;
    double reach_m = 0.0;  // half lengths + radii: the bounding-sphere test's constant
  };
  std::vector<SelfPair> pairs_;
  std::array<collision::Aabb, collision::ArmCapsuleModel::kMaxCapsules> boxes_of_caps_{};
  collision::ArmCapsuleModel arm_;
  const collision::LinkFrameSource* kinematics_;
  SceneClearanceConfig config_;
  int support_ = -1;
  std::array<bool, collision::ArmCapsuleModel::kMaxCapsules> contact_{};
  std::array<int, collision::ArmCapsuleModel::kMaxCapsules> world_order_{};  // distal first
  int world_count_ = 0;
  collision::LinkFrames frames_{};
  std::array<collision::Capsule, collision::ArmCapsuleModel::kMaxCapsules> caps_{};
  ClearanceWitness witness_{};
  SceneClearanceStats stats_{};
};

}  // namespace labmm::planners::grasp
