#include "labmm/planners/grasp/table_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace labmm::planners::grasp {
namespace robot = core::robot;

namespace {
// Depth of p inside the box (> 0 inside), or a non-positive value outside.
double inside_depth(const Eigen::Vector3d& p, const ClearanceBox& box) {
  return std::min((p - box.min_m).minCoeff(), (box.max_m - p).minCoeff());
}
}  // namespace

double segment_box_signed_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   const ClearanceBox& box) {
  // The squared distance along the segment is a convex piecewise quadratic whose pieces change
  // where a coordinate crosses a face plane: minimise each piece in closed form.
  const Eigen::Vector3d d = b - a;
  std::array<double, 8> t{};
  int n = 0;
  t[static_cast<std::size_t>(n++)] = 0.0;
  t[static_cast<std::size_t>(n++)] = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (const double plane : {box.min_m[i], box.max_m[i]}) {
      const double ti = (plane - a[i]) / d[i];
      if (ti > 0.0 && ti < 1.0) t[static_cast<std::size_t>(n++)] = ti;
    }
  }
  for (int i = 1; i < n; ++i) {  // insertion sort of ≤ 8 values
    const double v = t[static_cast<std::size_t>(i)];
    int j = i;
    for (; j > 0 && t[static_cast<std::size_t>(j - 1)] > v; --j) {
      t[static_cast<std::size_t>(j)] = t[static_cast<std::size_t>(j - 1)];
    }
    t[static_cast<std::size_t>(j)] = v;
  }
  double best_sq = std::numeric_limits<double>::infinity();
  for (int k = 0; k + 1 < n; ++k) {
    const double t0 = t[static_cast<std::size_t>(k)];
    const double t1 = t[static_cast<std::size_t>(k + 1)];
    const Eigen::Vector3d pm = a + 0.5 * (t0 + t1) * d;
    double qa = 0.0;  // Σ (c + t·d)² over the axes outside the box on this piece
    double qb = 0.0;
    double qc = 0.0;
    for (int i = 0; i < 3; ++i) {
      double c = 0.0;
      if (pm[i] < box.min_m[i]) {
        c = a[i] - box.min_m[i];
      } else if (pm[i] > box.max_m[i]) {
        c = a[i] - box.max_m[i];
      } else {
        continue;
      }
      qa += d[i] * d[i];
      qb += 2.0 * c * d[i];
      qc += c * c;
    }
    double ts = qa > 0.0 ? std::clamp(-qb / (2.0 * qa), t0, t1) : t0;
    best_sq = std::min(best_sq, std::max(0.0, (qa * ts + qb) * ts + qc));
  }
  if (best_sq > 0.0) return std::sqrt(best_sq);
  // Touching or inside: report how deep the segment goes (the depth is concave along the
  // segment, so its maximum lies at an endpoint, a face crossing or in between; sample them).
  double depth = 0.0;
  for (int k = 0; k < n; ++k) {
    const double tk = t[static_cast<std::size_t>(k)];
    depth = std::max(depth, inside_depth(a + tk * d, box));
    if (k + 1 < n) {
      depth = std::max(depth,
                       inside_depth(a + 0.5 * (tk + t[static_cast<std::size_t>(k + 1)]) * d, box));
    }
  }
  return -depth;
}

TableClearance::TableClearance(const robot::ArmModel& model, const robot::ArmFrames& frames)
    : model_(&model), frames_(frames), geometry_(robot::link_geometry_for(model)) {
  set_default_scene();
}

void TableClearance::set_default_scene() {
  box_count_ = 0;
  add_box({Eigen::Vector3d(0.50, -0.70, 0.26), Eigen::Vector3d(1.20, 0.50, 0.30), false});
  add_box({Eigen::Vector3d(-0.48, -0.395, -0.45), Eigen::Vector3d(0.48, 0.395, -0.01), true});
}

bool TableClearance::add_box(const ClearanceBox& box) {
  if (box_count_ >= kMaxBoxes) return false;
  boxes_[static_cast<std::size_t>(box_count_++)] = box;
  return true;
}

double TableClearance::clearance_m(const robot::Joints& q_rad) {
  robot::ArmCapsules caps;
  robot::arm_capsules(*model_, geometry_, frames_, q_rad, caps);
  // The gripper body ends short of the TCP; the fingers reach into the object.
  robot::Capsule& tool = caps[static_cast<std::size_t>(robot::CapsuleId::kTool)];
  const Eigen::Vector3d axis = tool.p1_m - tool.p0_m;
  const double length = axis.norm();
  if (length > finger_length_m) {
    tool.p1_m = tool.p0_m + axis * ((length - finger_length_m) / length);
  }
  double clearance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < box_count_; ++k) {
    const ClearanceBox& box = boxes_[static_cast<std::size_t>(k)];
    for (int c = 0; c < robot::kCapsuleCount; ++c) {
      if (box.is_mount && (c == static_cast<int>(robot::CapsuleId::kBase) ||
                           c == static_cast<int>(robot::CapsuleId::kShoulder))) {
        continue;
      }
      const robot::Capsule& cap = caps[static_cast<std::size_t>(c)];
      clearance =
          std::min(clearance, segment_box_signed_distance(cap.p0_m, cap.p1_m, box) - cap.radius_m);
    }
  }
  return clearance;
}

}  // namespace labmm::planners::grasp
