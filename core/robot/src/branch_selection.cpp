#include "labmm/core/robot/branch_selection.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace labmm::core::robot {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

bool within(const ArmModel& m, int i, double v) {
  return v >= m.q_min_rad[i] && v <= m.q_max_rad[i];
}
}  // namespace

AliasSet aliases_within_limits(const ArmModel& m, const Joints& q) {
  AliasSet out;
  if (!q.allFinite()) return out;
  // Per joint the value itself and, when it fits, the variant on the other side of zero.
  std::array<std::array<double, 2>, kDof> options{};
  std::array<int, kDof> n{};
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    options[k][0] = q[i];
    n[k] = 1;
    const double other = q[i] > 0.0 ? q[i] - kTwoPi : q[i] + kTwoPi;
    if (within(m, i, other)) options[k][static_cast<std::size_t>(n[k]++)] = other;
  }
  // Mixed-radix enumeration: the original (all digits 0) comes first.
  std::array<int, kDof> digit{};
  for (;;) {
    {
      Joints v;
      bool ok = true;
      for (int i = 0; i < kDof; ++i) {
        const auto k = static_cast<std::size_t>(i);
        v[i] = options[k][static_cast<std::size_t>(digit[k])];
        ok = ok && within(m, i, v[i]);
      }
      if (ok) out.q[static_cast<std::size_t>(out.count++)] = v;
    }
    int i = 0;
    for (; i < kDof; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (++digit[k] < n[k]) break;
      digit[k] = 0;
    }
    if (i == kDof) break;
  }
  return out;
}

Joints nearest_alias(const ArmModel& m, const Joints& q, const Joints& q_ref) {
  Joints out = q;
  for (int i = 0; i < kDof; ++i) {
    double best =
        within(m, i, q[i]) ? std::abs(q[i] - q_ref[i]) : std::numeric_limits<double>::infinity();
    for (const double shift : {-kTwoPi, kTwoPi}) {
      const double v = q[i] + shift;
      const double dist = std::abs(v - q_ref[i]);
      if (within(m, i, v) && dist < best) {
        best = dist;
        out[i] = v;
      }
    }
  }
  return out;
}

double weighted_distance(const Joints& q, const Joints& q_ref, const Joints& w) {
  return (w.array() * (q - q_ref).array().abs()).sum();
}

Joints default_branch_weights() {
  Joints w;
  w << 2.0, 2.0, 1.5, 1.0, 1.0, 1.0;
  return w;
}

NearestBranch nearest_branch(const ArmModel& m, const IkSolutions& s, const Joints& q_ref,
                             const Joints& w) {
  NearestBranch best;
  best.distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < s.count; ++k) {
    const Joints v = nearest_alias(m, s.q[static_cast<std::size_t>(k)], q_ref);
    const double dist = weighted_distance(v, q_ref, w);
    if (dist < best.distance) {
      best.index = k;
      best.q = v;
      best.distance = dist;
    }
  }
  if (best.index < 0) best.distance = 0.0;
  return best;
}

IkTracker::IkTracker(const ArmModel& model, const Joints& q_start_rad, double max_step_rad,
                     const Joints& weights)
    : model_(&model), q_(q_start_rad), weights_(weights), max_step_rad_(max_step_rad) {}

IkTracker::Result IkTracker::update(const Pose& T) {
  const IkSolutions s = solve_ik(*model_, T, q_[5]);
  last_status_ = s.status;
  if (s.count == 0) return Result::kUnreachable;
  const NearestBranch nb = nearest_branch(*model_, s, q_, weights_);
  if ((nb.q - q_).cwiseAbs().maxCoeff() > max_step_rad_) return Result::kJumpRejected;
  q_ = nb.q;
  return Result::kOk;
}

}  // namespace labmm::core::robot
