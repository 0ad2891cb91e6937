#include "labmm/planners/grasp/grasp_objective.hpp"

#include <cmath>

#include "labmm/core/robot/branch_selection.hpp"

namespace labmm::planners::grasp {
namespace robot = core::robot;

const char* to_string(Infeasible reason) {
  switch (reason) {
    case Infeasible::kNone:
      return "none";
    case Infeasible::kUnreachable:
      return "unreachable";
    case Infeasible::kJointLimits:
      return "joint_limits";
    case Infeasible::kSingular:
      return "singular";
    case Infeasible::kCollision:
      return "collision";
  }
  return "unknown";
}

int branch_of(const robot::ArmModel& m, const Joints& q) {
  const double shoulder = m.dh.a_m[1] * std::cos(q[1]) + m.dh.a_m[2] * std::cos(q[1] + q[2]) +
                          m.dh.d_m[4] * std::sin(q[1] + q[2] + q[3]);
  return (shoulder >= 0.0 ? 4 : 0) | (std::sin(q[4]) >= 0.0 ? 2 : 0) |
         (std::sin(q[2]) >= 0.0 ? 1 : 0);
}

ConfigScore score_configuration(const robot::ArmModel& m, const Joints& q_in,
                                const Joints* q_current, const ObjectiveWeights& w,
                                const Constraints& c) {
  ConfigScore s;
  s.q_rad = q_current != nullptr ? robot::nearest_alias(m, q_in, *q_current) : q_in;
  s.margins = robot::singularity_margins(m, s.q_rad);
  s.manipulability = std::abs(s.margins.det_j);
  s.branch = branch_of(m, s.q_rad);
  const Joints limit = robot::joint_limit_margins(m, s.q_rad);
  s.joint_limit_margin_rad = limit.minCoeff();
  double limit_term = 0.0;
  for (int i = 0; i < robot::kDof; ++i) {
    const double u = 1.0 - limit[i] / w.joint_limit_zone_rad;
    if (u > 0.0) limit_term += u * u;
  }
  if (q_current != nullptr) {
    s.distance_rad = robot::weighted_distance(s.q_rad, *q_current, robot::default_branch_weights());
  }
  const double a2 = std::abs(m.dh.a_m[1]);
  const double a3 = std::abs(m.dh.a_m[2]);
  const double det_ref = a2 * a3 * (a2 + a3 + std::abs(m.dh.d_m[4]));
  // Floor the log so that an exact singularity still gives a finite (very bad) number.
  const double log_m = std::log(std::max(s.manipulability / det_ref, 1e-300));
  s.objective = w.singularity * log_m - w.joint_limit * limit_term - w.distance * s.distance_rad;
  if (s.joint_limit_margin_rad < 0.0) {
    s.failed = Infeasible::kJointLimits;
  } else if (s.margins.min_normalised < c.singular_floor) {
    s.failed = Infeasible::kSingular;
  }
  return s;
}

}  // namespace labmm::planners::grasp
