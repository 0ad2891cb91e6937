#include "labmm/planners/motion/goal_set.hpp"

#include <cmath>
#include <limits>

#include "labmm/core/robot/inverse_kinematics.hpp"

namespace labmm::planners::motion {

JointVector nearest_alias(const JointVector& q, const JointVector& reference,
                          const JointLimits& limits) {
  constexpr double kTwoPi = 6.283185307179586;
  JointVector out = q;
  for (int j = 0; j < q.size(); ++j) {
    double best = q[j];
    double best_d = limits.lower[j] <= q[j] && q[j] <= limits.upper[j]
                        ? std::abs(q[j] - reference[j])
                        : std::numeric_limits<double>::infinity();
    // The alias nearest the reference is q + 2πk with k = round((ref - q) / 2π); its
    // neighbours are tried too in case the limits cut it off.
    const double k0 = std::round((reference[j] - q[j]) / kTwoPi);
    for (double k : {k0 - 1.0, k0, k0 + 1.0}) {
      const double v = q[j] + k * kTwoPi;
      if (v < limits.lower[j] || v > limits.upper[j]) {
        continue;
      }
      const double d = std::abs(v - reference[j]);
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
    out[j] = best;
  }
  return out;
}

std::vector<JointVector> nearest_alias_goals(const std::vector<JointVector>& goals,
                                             const JointVector& start, const JointLimits& limits) {
  std::vector<JointVector> out;
  out.reserve(goals.size());
  for (const JointVector& g : goals) {
    const JointVector a = nearest_alias(g, start, limits);
    bool duplicate = false;
    for (const JointVector& o : out) {
      duplicate = duplicate || (o - a).cwiseAbs().maxCoeff() < 1e-9;
    }
    if (!duplicate) {
      out.push_back(a);
    }
  }
  return out;
}

std::vector<JointVector> goals_from_pose(const core::robot::ArmModel& model,
                                         const core::robot::Pose& T_dhbase_flange,
                                         const JointVector& start, const JointLimits& limits) {
  const core::robot::IkSolutions ik = core::robot::solve_ik(model, T_dhbase_flange, start[5]);
  std::vector<JointVector> branches;
  for (int i = 0; i < ik.count; ++i) {
    branches.push_back(ik.q[static_cast<std::size_t>(i)]);
  }
  return nearest_alias_goals(branches, start, limits);
}

}  // namespace labmm::planners::motion
