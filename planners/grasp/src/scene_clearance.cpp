#include "labmm/planners/grasp/scene_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "labmm/planners/collision/primitive_distance.hpp"

namespace labmm::planners::grasp {
namespace col = collision;

namespace {
// Distance between two AABBs (0 when they overlap): a lower bound on the distance between
// anything inside them.
double aabb_gap(const col::Aabb& a, const col::Aabb& b) {
  const Eigen::Vector3d gap =
      (b.min - a.max).cwiseMax(a.min - b.max).cwiseMax(Eigen::Vector3d::Zero());
  return gap.norm();
}

// How deep segment a..b goes into the box of half extents h (both in the box frame): the largest
// over the segment of the distance to the nearest face, min_i (h_i - |x_i(t)|). That is a concave
// function of t (a minimum of concave ones), so a golden-section search finds its maximum.
double segment_box_depth_local(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& h) {
  const Eigen::Vector3d d = b - a;
  auto depth = [&](double t) { return (h - (a + t * d).cwiseAbs()).minCoeff(); };
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0.0;
  double hi = 1.0;
  double x1 = hi - kInvPhi * (hi - lo);
  double x2 = lo + kInvPhi * (hi - lo);
  double f1 = depth(x1);
  double f2 = depth(x2);
  for (int k = 0; k < 40; ++k) {  // 0.618^40 ≈ 4e-9 of the segment
    if (f1 < f2) {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInvPhi * (hi - lo);
      f2 = depth(x2);
    } else {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInvPhi * (hi - lo);
      f1 = depth(x1);
    }
  }
  return std::max({depth(0.0), depth(1.0), f1, f2, 0.0});
}
}  // namespace

SceneClearance::SceneClearance(const col::Scene& scene, const col::ArmCapsuleModel& arm,
                               const col::LinkFrameSource& kinematics,
                               const SceneClearanceConfig& config)
    : arm_(arm), kinematics_(&kinematics), config_(config) {
  objects_.reserve(scene.objects.size());
  near_.resize(scene.objects.size());
  aabbs_.reserve(scene.objects.size());
  boxes_.reserve(scene.objects.size());
  for (const col::SceneObject& obj : scene.objects) {
    col::Scene one;
    one.name = obj.name;
    one.objects.push_back(obj);
    objects_.emplace_back(one);
    aabbs_.push_back(objects_.back().object_aabb(0));
    // Boxes are measured here with planners/collision's own segment-box distance, in the same
    // arithmetic as CollisionWorld (so the values agree to the bit), plus a penetration depth.
    Box box;
    box.is_box = obj.kind == col::SceneObject::Kind::kBox;
    box.R_box_world = obj.pose.linear().transpose();
    box.p_world_box = obj.pose.translation();
    box.half_extents = obj.half_extents_m;
    boxes_.push_back(box);
  }
  for (const auto& [i, j] : arm_.self_pairs()) {
    const col::LinkCapsule& a = arm_.capsule(i);
    const col::LinkCapsule& b = arm_.capsule(j);
    pairs_.push_back({i, j,
                      0.5 * (a.b_local - a.a_local).norm() + 0.5 * (b.b_local - b.a_local).norm() +
                          a.radius_m + b.radius_m});
  }
  // Distal capsules (tool, wrists) are nearest the table: testing them first makes the bound
  // tight early, so the AABB cull drops most of the rest.
  for (int i = arm_.capsule_count() - 1; i >= 0; --i) {
    const col::LinkCapsule& c = arm_.capsule(i);
    contact_[static_cast<std::size_t>(i)] = c.name.substr(0, 6) == "finger";
    if (c.check_world) world_order_[static_cast<std::size_t>(world_count_++)] = i;
  }
}

SceneClearance::~SceneClearance() = default;

const std::string& SceneClearance::object_name(int index) const {
  return objects_.at(static_cast<std::size_t>(index)).object_name(0);
}

void SceneClearance::set_object(const core::robot::Pose& T_base_object) {
  // A vertical segment from just above the object frame's origin down by support_depth_m: the
  // objects it touches (exactly, within the slack) hold the object up; the highest of them (by
  // its AABB top) is the one the fingers reach down to. An AABB test alone would take an
  // instrument turned 45° beside the object for its support.
  const Eigen::Vector3d p = T_base_object.translation();
  const double s = config_.support_slack_m;
  const col::Capsule ray{p - config_.support_depth_m * Eigen::Vector3d::UnitZ(),
                         p + s * Eigen::Vector3d::UnitZ(), 0.0};
  const col::Aabb ray_box = col::aabb_of(ray, s);
  support_ = -1;
  double top = -std::numeric_limits<double>::infinity();
  for (int o = 0; o < object_count(); ++o) {
    const col::Aabb& a = aabbs_[static_cast<std::size_t>(o)];
    if (!ray_box.overlaps(a) || a.max.z() <= top) continue;
    if (objects_[static_cast<std::size_t>(o)].capsule_distance(ray) > s) continue;
    top = a.max.z();
    support_ = o;
  }
}

double SceneClearance::clearance_m(const core::robot::Joints& q_rad) {
  return query(q_rad, config_.reach_m);
}

double SceneClearance::exact_clearance_m(const core::robot::Joints& q_rad) {
  return query(q_rad, std::numeric_limits<double>::infinity());
}

double SceneClearance::object_distance(int o, const col::Capsule& c) {
  ++stats_.object_tests;
  const Box& box = boxes_[static_cast<std::size_t>(o)];
  if (!box.is_box) {
    ++stats_.mesh_tests;
    return objects_[static_cast<std::size_t>(o)].capsule_distance(c);  // FCL: 0 in contact
  }
  const Eigen::Vector3d a = box.R_box_world * (c.a - box.p_world_box);
  const Eigen::Vector3d b = box.R_box_world * (c.b - box.p_world_box);
  const double d = col::segment_box_distance_local(a, b, box.half_extents);
  if (d > 0.0) return d - c.radius_m;
  return -segment_box_depth_local(a, b, box.half_extents) - c.radius_m;
}

double SceneClearance::query(const core::robot::Joints& q_rad, double reach_m) {
  ++stats_.queries;
  kinematics_->link_frames(q_rad, frames_);
  arm_.place(frames_, caps_.data());
  witness_ = ClearanceWitness{reach_m, -1, -1, -1};
  double best = reach_m;
  // Self pairs first: the wrist capsules are within ~1 cm of each other at every configuration,
  // so they set a tight bound at once and the AABB cull below then drops nearly every object.
  if (config_.self_collision) {
    const double credit = config_.self_credit_m;
    // Self distances count with the credit while apart, without it (signed) in contact.
    auto reported = [credit](double contact) { return contact > 0.0 ? contact + credit : contact; };
    for (const SelfPair& pair : pairs_) {
      const col::Capsule& a = caps_[static_cast<std::size_t>(pair.i)];
      const col::Capsule& b = caps_[static_cast<std::size_t>(pair.j)];
      // Bounding spheres of the two segments first (a lower bound on the signed distance; the
      // segment lengths and radii are constants of the model).
      const double lower = (0.5 * (a.a + a.b - b.a - b.b)).norm() - pair.reach_m;
      if (reported(lower) >= best) continue;
      ++stats_.self_tests;
      const double d =
          reported(col::segment_segment_distance(a.a, a.b, b.a, b.b) - a.radius_m - b.radius_m);
      if (d < best) {
        best = d;
        witness_ = ClearanceWitness{d, pair.i, -1, pair.j};
      }
    }
  }
  if (world_count_ == 0) return best;
  // The whole arm's AABB first: an object farther from it than the bound is dropped for every
  // capsule at once (the floor, the legs, the shelf, most instruments).
  for (int k = 0; k < world_count_; ++k) {
    boxes_of_caps_[static_cast<std::size_t>(k)] = col::aabb_of(
        caps_[static_cast<std::size_t>(world_order_[static_cast<std::size_t>(k)])], 0.0);
  }
  col::Aabb arm_box = boxes_of_caps_[0];
  for (int k = 1; k < world_count_; ++k) {
    arm_box.min = arm_box.min.cwiseMin(boxes_of_caps_[static_cast<std::size_t>(k)].min);
    arm_box.max = arm_box.max.cwiseMax(boxes_of_caps_[static_cast<std::size_t>(k)].max);
  }
  int near_count = 0;
  for (int o = 0; o < object_count(); ++o) {
    const double gap = aabb_gap(arm_box, aabbs_[static_cast<std::size_t>(o)]);
    if (gap > 0.0 && gap >= best) continue;
    near_[static_cast<std::size_t>(near_count++)] = o;
  }
  // Objects whose AABB is farther than the best so far cannot lower it. Once something
  // penetrates, the other overlapping AABBs are still measured: the deepest penetration is the
  // value (a slope for the optimiser to climb out along).
  for (int k = 0; k < world_count_ && near_count > 0; ++k) {
    const int i = world_order_[static_cast<std::size_t>(k)];
    const col::Capsule& c = caps_[static_cast<std::size_t>(i)];
    const col::Aabb& box = boxes_of_caps_[static_cast<std::size_t>(k)];
    const bool contact = contact_[static_cast<std::size_t>(i)];
    for (int n = 0; n < near_count; ++n) {
      const int o = near_[static_cast<std::size_t>(n)];
      if (contact && o == support_) continue;
      const double gap = aabb_gap(box, aabbs_[static_cast<std::size_t>(o)]);
      if (gap > 0.0 && gap >= best) continue;
      const double d = object_distance(o, c);
      if (d < best) {
        best = d;
        witness_ = ClearanceWitness{d, i, o, -1};
      }
    }
  }
  return best;
}

}  // namespace labmm::planners::grasp
