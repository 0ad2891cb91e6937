// RRT-Connect and RRT* on seeded queries in the lab scene: solved, collision-free when re-checked
// at a finer resolution, deterministic, identical in any slicing, and clear failures.
#include <gtest/gtest.h>

#include <cmath>

#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/collision/robot_link_frames.hpp"
#include "labmm/planners/motion/checker_state_validator.hpp"
#include "labmm/planners/motion/goal_set.hpp"
#include "labmm/planners/motion/motion_planner.hpp"
#include "labmm/test/test_options.hpp"

namespace col = labmm::planners::collision;
namespace mo = labmm::planners::motion;
using mo::JointVector;

namespace {

struct Lab {
  col::CollisionWorld world{col::default_lab_scene()};
  col::ArmCapsuleModel model = col::ArmCapsuleModel::ur5e();
  col::RobotLinkFrames frames{labmm::core::robot::ur5e_model()};
  col::ArmCollisionChecker checker{world, model, frames};
  mo::JointLimits limits = mo::ur_planning_limits();
  mo::CheckerStateValidator states{checker, limits};
  // The re-check: no padding at all, 10× finer than planning.
  col::ArmCollisionChecker strict{world, model, frames, {0.0, 0.0}};

  JointVector random_valid(mo::Rng& rng) {
    for (;;) {
      JointVector q;
      for (int j = 0; j < 6; ++j) {
        q[j] = rng.uniform(-3.1416, 3.1416);
      }
      if (checker.is_valid(q)) {
        return q;
      }
    }
  }

  void expect_free(const mo::Path& path, double resolution) {
    for (std::size_t i = 1; i < path.size(); ++i) {
      const JointVector d = path[i] - path[i - 1];
      const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / resolution)));
      for (int k = 0; k <= n; ++k) {
        const JointVector q = path[i - 1] + d * (static_cast<double>(k) / n);
        ASSERT_TRUE(strict.is_valid(q)) << "segment " << i << " step " << k;
        ASSERT_TRUE(limits.contains(q));
      }
    }
  }
};

mo::MotionPlannerConfig config_for(mo::PlannerKind kind, std::uint64_t seed) {
  mo::MotionPlannerConfig c;
  c.kind = kind;
  c.seed = seed;
  c.rrt_star.max_iterations = 400;
  return c;
}

}  // namespace

class PlannerKinds : public ::testing::TestWithParam<mo::PlannerKind> {};

TEST_P(PlannerKinds, SolvesSeededQueriesWithFreePathsAndTrajectories) {
  Lab lab;
  mo::Rng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(6);
  for (std::uint64_t c = 0; c < cases; ++c) {
    SCOPED_TRACE(c);
    mo::PlanRequest request;
    request.start = lab.random_valid(rng);
    request.goals = {lab.random_valid(rng)};
    mo::MotionPlanner planner(lab.states, lab.limits, config_for(GetParam(), 100 + c));
    const mo::PlanResult& r = planner.plan(request);
    ASSERT_EQ(r.status, mo::PlannerStatus::kSolved)
        << mo::to_string(r.status) << " expansions " << r.planner_stats.expansions << " nodes "
        << r.planner_stats.nodes;
    EXPECT_LT((r.path.front() - request.start).norm(), 1e-12);
    EXPECT_LT(
        (r.path.back() - mo::nearest_alias(request.goals[0], request.start, lab.limits)).norm(),
        1e-12);
    EXPECT_LE(r.length_rad, r.raw_length_rad + 1e-9);
    lab.expect_free(r.raw_path, 0.005);
    lab.expect_free(r.path, 0.005);
    // The streamed trajectory (blends included) at its 500 Hz samples.
    for (const auto& s : r.trajectory.sample_uniform(0.002)) {
      ASSERT_TRUE(lab.strict.is_valid(s.q_rad)) << "t " << s.t_s;
    }
    EXPECT_GT(r.trajectory.duration_s(), 0.0);
    EXPECT_GT(r.state_checks, 0U);
  }
}

TEST_P(PlannerKinds, SameSeedSamePathInAnySlicing) {
  Lab lab;
  mo::Rng rng(labmm::test::seed() + 7);
  mo::PlanRequest request;
  request.start = lab.random_valid(rng);
  request.goals = {lab.random_valid(rng), lab.random_valid(rng)};
  mo::MotionPlannerConfig one = config_for(GetParam(), 42);
  one.expansions_per_step = 1;
  mo::MotionPlannerConfig many = config_for(GetParam(), 42);
  many.expansions_per_step = 1000;
  mo::MotionPlanner a(lab.states, lab.limits, one);
  mo::MotionPlanner b(lab.states, lab.limits, many);
  const mo::PlanResult ra = a.plan(request);
  const mo::PlanResult rb = b.plan(request);
  ASSERT_EQ(ra.status, mo::PlannerStatus::kSolved);
  ASSERT_EQ(ra.raw_path.size(), rb.raw_path.size());
  ASSERT_EQ(ra.path.size(), rb.path.size());
  for (std::size_t i = 0; i < ra.path.size(); ++i) {
    EXPECT_EQ(ra.path[i], rb.path[i]);  // bitwise
  }
  EXPECT_EQ(ra.trajectory.duration_s(), rb.trajectory.duration_s());
}

INSTANTIATE_TEST_SUITE_P(Planners, PlannerKinds,
                         ::testing::Values(mo::PlannerKind::kRrtConnect,
                                           mo::PlannerKind::kRrtStar));

TEST(Planners, InvalidStartAndGoalAreReported) {
  Lab lab;
  mo::Rng rng(labmm::test::seed() + 3);
  JointVector folded;
  folded << 0, -1.5708, 3.1, -1.5708, 0, 0;  // self-collision
  mo::MotionPlanner planner(lab.states, lab.limits, {});
  EXPECT_EQ(planner.plan({folded, {lab.random_valid(rng)}}).status,
            mo::PlannerStatus::kStartInvalid);
  EXPECT_EQ(planner.plan({lab.random_valid(rng), {folded}}).status,
            mo::PlannerStatus::kGoalInvalid);
  EXPECT_EQ(planner.plan({lab.random_valid(rng), {}}).status, mo::PlannerStatus::kGoalInvalid);
}

namespace {
// A wall across joint 1's whole range: start and goal on opposite sides have no path.
class WallValidator final : public mo::StateValidator {
 public:
  bool is_valid(const JointVector& q) override { return q[0] < -0.5 || q[0] > 0.5; }
};
}  // namespace

TEST(Planners, NoPathWithinTheBudget) {
  WallValidator wall;
  mo::JointLimits limits;
  for (mo::PlannerKind kind : {mo::PlannerKind::kRrtConnect, mo::PlannerKind::kRrtStar}) {
    mo::MotionPlannerConfig config;
    config.kind = kind;
    config.rrt_connect.max_expansions = 300;
    config.rrt_star.max_iterations = 200;
    mo::MotionPlanner planner(wall, limits, config);
    JointVector a = JointVector::Zero();
    a[0] = -1.0;
    JointVector b = JointVector::Zero();
    b[0] = 1.0;
    EXPECT_EQ(planner.plan({a, {b}}).status, mo::PlannerStatus::kBudgetExhausted);
  }
}

TEST(Planners, GoalsAreMovedToTheirNearestAlias) {
  WallValidator open_space;  // the wall is far from this query
  mo::JointLimits limits;
  JointVector start = JointVector::Constant(1.0);
  JointVector goal = JointVector::Constant(1.2);
  goal[3] -= 2.0 * M_PI;  // an alias 2π away on joint 4
  mo::MotionPlanner planner(open_space, limits, {});
  const mo::PlanResult& r = planner.plan({start, {goal}});
  ASSERT_EQ(r.status, mo::PlannerStatus::kSolved);
  EXPECT_NEAR(r.path.back()[3], 1.2, 1e-12);
  EXPECT_NEAR(r.length_rad, std::sqrt(6.0) * 0.2, 1e-9);  // the straight motion
}

TEST(Planners, RrtStarCostNeverIncreasesWithIterations) {
  Lab lab;
  mo::Rng rng(labmm::test::seed() + 11);
  mo::RrtStarConfig config;
  config.max_iterations = 600;
  mo::MotionValidator motions(lab.states, 0.05);
  mo::RrtStar planner(motions, lab.limits, config);
  mo::PlanRequest request{lab.random_valid(rng), {lab.random_valid(rng)}};
  auto status = planner.start(request, 5);
  double previous = std::numeric_limits<double>::infinity();
  while (status == mo::PlannerStatus::kRunning) {
    status = planner.step(50);
    EXPECT_LE(planner.best_cost(), previous);
    previous = planner.best_cost();
  }
  ASSERT_EQ(status, mo::PlannerStatus::kSolved);
  EXPECT_NEAR(mo::path_length(planner.path()), planner.best_cost(), 1e-9);
}

TEST(Planners, ReplansFromTheCurrentState) {
  Lab lab;
  mo::Rng rng(labmm::test::seed() + 13);
  mo::MotionPlanner planner(lab.states, lab.limits, {});
  const mo::PlanResult first = planner.plan({lab.random_valid(rng), {lab.random_valid(rng)}});
  ASSERT_EQ(first.status, mo::PlannerStatus::kSolved);
  const JointVector current = first.trajectory.sample(0.4 * first.trajectory.duration_s()).q_rad;
  ASSERT_EQ(planner.replan(current, {lab.random_valid(rng)}),
            mo::PlannerStatus::kRunning == planner.status() ? mo::PlannerStatus::kRunning
                                                            : planner.status());
  while (planner.step() == mo::PlannerStatus::kRunning) {
  }
  ASSERT_EQ(planner.status(), mo::PlannerStatus::kSolved);
  EXPECT_LT((planner.result().path.front() - current).norm(), 1e-12);
}
