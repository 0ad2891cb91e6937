#include "planning_queries.hpp"

#include <cmath>

#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/planners/motion/goal_set.hpp"
#include "labmm/planners/motion/rng.hpp"

namespace labmm::bench {

namespace mo = planners::motion;
using core::robot::Pose;

namespace {

Pose table_pose(mo::Rng& rng) {
  // Flange 0.20-0.32 m above the table top (fingertips clear of it), tool axis down.
  Pose T = Pose::Identity();
  const double yaw = rng.uniform(-3.14159, 3.14159);
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() =
      Eigen::Vector3d(rng.uniform(0.55, 0.78), rng.uniform(-0.20, 0.15), rng.uniform(0.50, 0.62));
  return T;
}

Pose shelf_pose(mo::Rng& rng) {
  // Flange just inside a compartment's opening (y 0.52), tool axis into the shelf (+y); the
  // camera up or down, lower or upper compartment.
  Pose T = Pose::Identity();
  const double roll = rng.below(2) == 0 ? 0.0 : 3.14159265358979;
  T.linear() = (Eigen::AngleAxisd(-1.5707963267949, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  const bool upper = rng.below(2) == 1;
  T.translation() = Eigen::Vector3d(rng.uniform(0.08, 0.32), rng.uniform(0.50, 0.56),
                                    upper ? rng.uniform(0.50, 0.58) : rng.uniform(0.13, 0.21));
  return T;
}

std::vector<mo::JointVector> valid_branches(const core::robot::ArmModel& model, const Pose& T,
                                            planners::collision::ArmCollisionChecker& checker,
                                            const mo::JointLimits& limits) {
  const core::robot::IkSolutions ik = core::robot::solve_ik(model, T);
  std::vector<mo::JointVector> out;
  for (int i = 0; i < ik.count; ++i) {
    const mo::JointVector q =
        mo::nearest_alias(ik.q[static_cast<std::size_t>(i)], mo::JointVector::Zero(), limits);
    if (limits.contains(q) && checker.is_valid(q)) {
      out.push_back(q);
    }
  }
  return out;
}

}  // namespace

std::vector<PlanningQuery> make_planning_queries(const core::robot::ArmModel& model,
                                                 planners::collision::ArmCollisionChecker& checker,
                                                 const mo::JointLimits& limits, int count,
                                                 std::uint64_t seed) {
  mo::Rng rng(seed);
  std::vector<PlanningQuery> out;
  while (static_cast<int>(out.size()) < count) {
    const bool to_shelf = out.size() % 2 == 0;
    const Pose table = table_pose(rng);
    const Pose shelf = shelf_pose(rng);
    const auto at_table = valid_branches(model, table, checker, limits);
    const auto at_shelf = valid_branches(model, shelf, checker, limits);
    if (at_table.empty() || at_shelf.empty()) {
      continue;  // a pose the arm cannot take without touching something: draw again
    }
    const auto& from = to_shelf ? at_table : at_shelf;
    const auto& to = to_shelf ? at_shelf : at_table;
    PlanningQuery q;
    q.kind = to_shelf ? "table_to_shelf" : "shelf_to_table";
    q.request.start = from[rng.below(from.size())];
    q.request.goals = mo::nearest_alias_goals(to, q.request.start, limits);
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace labmm::bench
