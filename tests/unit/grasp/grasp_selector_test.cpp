// The NLopt grasp selection: better than the canonical grasp, constraints always met, the same
// seed gives the same choice, small object motion keeps the branch, infeasible requests say why,
// and a step never spends more than its evaluation budget.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/planners/grasp/grasp_selector.hpp"
#include "labmm/planners/grasp/table_clearance.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;
namespace grasp = labmm::planners::grasp;
using robot::Pose;

namespace {
constexpr double kPi = std::numbers::pi;

// An object on the lab table in front of the arm (its face 0.03 m above the table top).
Pose table_pose(robot::SplitMixRng& rng) {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(rng.uniform(0.55, 0.75), rng.uniform(-0.35, 0.35), 0.33);
  T.rotate(Eigen::AngleAxisd(rng.uniform(-0.08, 0.08), Eigen::Vector3d::UnitX()));
  T.rotate(Eigen::AngleAxisd(rng.uniform(-kPi, kPi), Eigen::Vector3d::UnitZ()));
  return T;
}

struct Fixture {
  robot::ArmModel model = robot::ur5e_model();
  robot::ArmFrames frames;
  grasp::TableClearance clearance{model, frames};
  grasp::GraspFamily family = grasp::define_grasp(0.01, 0.05, 0.10);

  grasp::GraspRequest request(const Pose& T_o, const robot::Joints* q = nullptr) const {
    grasp::GraspRequest r;
    r.T_base_object = T_o;
    r.families = &family;
    r.family_count = 1;
    r.q_current_rad = q;
    return r;
  }

  // Every constraint, from scratch.
  void expect_constraints_met(const grasp::GraspSelector& sel, const Pose& T_o,
                              const grasp::GraspChoice& c) {
    ASSERT_TRUE(c.ok());
    EXPECT_TRUE(grasp::params_within(family, c.params, 1e-7));
    const Pose fk = robot::fk_frame(model, frames, c.score.q_rad, robot::Frame::kTcp);
    EXPECT_LT((fk.matrix() - c.T_base_tcp.matrix()).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((grasp::grasp_pose(family, T_o, c.params).matrix() - c.T_base_tcp.matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    EXPECT_GE(robot::singularity_margins(model, c.score.q_rad).min_normalised,
              sel.config().constraints.singular_floor);
    EXPECT_GE(robot::joint_limit_margins(model, c.score.q_rad).minCoeff(), 0.0);
    EXPECT_GE(clearance.clearance_m(c.score.q_rad), sel.config().constraints.min_clearance_m);
    EXPECT_EQ(grasp::branch_of(model, c.score.q_rad), c.branch);
  }
};

grasp::SelectorConfig manipulability_only() {
  grasp::SelectorConfig cfg;
  cfg.weights.distance = 0.0;
  return cfg;
}
}  // namespace

TEST(GraspSelector, ImprovesOnTheCanonicalGraspAndMeetsEveryConstraint) {
  Fixture fx;
  grasp::GraspSelector sel(fx.model, fx.frames, &fx.clearance, manipulability_only());
  robot::SplitMixRng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(12);
  int improved = 0;
  int canonical_feasible = 0;
  double log_gain = 0.0;
  for (std::uint64_t i = 0; i < cases; ++i) {
    const Pose T_o = table_pose(rng);
    const grasp::GraspRequest req = fx.request(T_o);
    const grasp::GraspChoice canonical = sel.evaluate(req, 0, grasp::GraspParams{});
    const grasp::GraspChoice c = sel.select(req);
    ASSERT_TRUE(c.ok()) << "case " << i << ": " << grasp::to_string(c.status);
    fx.expect_constraints_met(sel, T_o, c);
    EXPECT_GT(c.evaluations, 0);
    if (!canonical.ok()) continue;
    ++canonical_feasible;
    EXPECT_GE(c.score.manipulability, canonical.score.manipulability * (1.0 - 1e-9));
    if (c.score.manipulability > canonical.score.manipulability * 1.001) ++improved;
    log_gain += std::log(c.score.manipulability / canonical.score.manipulability);
  }
  ASSERT_GT(canonical_feasible, 0);
  // The canonical grasp is almost never the family's best: most selections beat it clearly.
  EXPECT_GE(improved * 2, canonical_feasible);
  EXPECT_GT(log_gain / canonical_feasible, 0.01);
}

TEST(GraspSelector, SameSeedGivesTheSameChoice) {
  Fixture fx;
  robot::SplitMixRng rng(labmm::test::seed() + 10);
  const auto cases = labmm::test::case_count(12) / 2 + 1;
  for (std::uint64_t i = 0; i < cases; ++i) {
    const Pose T_o = table_pose(rng);
    robot::Joints q0;
    q0 << 0.1, -1.6, 1.5, -1.5, -1.57, 0.2;
    grasp::GraspSelector a(fx.model, fx.frames, &fx.clearance);
    grasp::GraspSelector b(fx.model, fx.frames, &fx.clearance);
    const grasp::GraspChoice ca = a.select(fx.request(T_o, &q0));
    const grasp::GraspChoice cb = b.select(fx.request(T_o, &q0));
    const grasp::GraspChoice ca2 = a.select(fx.request(T_o, &q0));
    ASSERT_EQ(ca.status, cb.status);
    ASSERT_EQ(ca.evaluations, cb.evaluations);
    ASSERT_EQ(0, std::memcmp(ca.score.q_rad.data(), cb.score.q_rad.data(), sizeof(double) * 6));
    ASSERT_EQ(0, std::memcmp(ca.score.q_rad.data(), ca2.score.q_rad.data(), sizeof(double) * 6));
  }
}

TEST(GraspSelector, SymmetricCopyOfTheCanonicalGraspGivesTheSameGrasp) {
  // The canonical grasp turned by π about the tool axis is the same two-jaw grasp: the selection
  // reaches the same manipulability (branches may differ: elbow pairs tie exactly).
  Fixture fx;
  grasp::GraspFamily turned = fx.family;
  turned.T_object_tcp =
      fx.family.T_object_tcp * Pose(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  grasp::GraspSelector sel(fx.model, fx.frames, &fx.clearance, manipulability_only());
  robot::SplitMixRng rng(labmm::test::seed() + 20);
  const auto cases = labmm::test::case_count(12) / 2 + 1;
  for (std::uint64_t i = 0; i < cases; ++i) {
    const Pose T_o = table_pose(rng);
    grasp::GraspRequest r = fx.request(T_o);
    const grasp::GraspChoice a = sel.select(r);
    r.families = &turned;
    const grasp::GraspChoice b = sel.select(r);
    ASSERT_TRUE(a.ok() && b.ok());
    // The search runs mirrored (the tool-frame tilt changes sign), so the two runs stop at
    // slightly different points of the same optimum: equal to well within the 2 % goal.
    EXPECT_NEAR(b.score.manipulability, a.score.manipulability, 0.005 * a.score.manipulability);
  }
}

TEST(GraspSelector, FollowingASlowlyMovingObjectKeepsTheBranch) {
  Fixture fx;
  grasp::GraspSelector sel(fx.model, fx.frames, &fx.clearance);
  robot::SplitMixRng rng(labmm::test::seed() + 30);
  const auto cases = labmm::test::case_count(12) / 3 + 1;
  for (std::uint64_t i = 0; i < cases; ++i) {
    Pose T_o = table_pose(rng);
    sel.reset_follow();
    grasp::GraspRequest req = fx.request(T_o);
    grasp::GraspChoice c = sel.select(req);
    ASSERT_TRUE(c.ok());
    const int branch = c.branch;
    robot::Joints q = c.score.q_rad;
    // 2 mm and 1° per frame (a book nudged across the table), 30 frames.
    const double dx = rng.uniform(-0.002, 0.002);
    const double dy = rng.uniform(-0.002, 0.002);
    const double dyaw = rng.uniform(-1.0, 1.0) * kPi / 180.0;
    for (int frame = 0; frame < 30; ++frame) {
      T_o.pretranslate(Eigen::Vector3d(dx, dy, 0.0));
      T_o.rotate(Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()));
      req = fx.request(T_o, &q);
      req.follow = true;
      c = sel.select(req);
      ASSERT_TRUE(c.ok()) << "frame " << frame;
      ASSERT_EQ(c.branch, branch) << "case " << i << " frame " << frame;
      // Continuity: no joint jumps between frames (no ±2π alias or symmetry-copy flip).
      ASSERT_LT((c.score.q_rad - q).cwiseAbs().maxCoeff(), 0.3) << "frame " << frame;
      q = c.score.q_rad;
      fx.expect_constraints_met(sel, T_o, c);
    }
  }
}

TEST(GraspSelector, InfeasibleRequestsSayWhy) {
  Fixture fx;
  grasp::GraspSelector sel(fx.model, fx.frames, &fx.clearance);
  // Far out of reach.
  Pose far = Pose::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0.0, 0.3);
  grasp::GraspChoice c = sel.select(fx.request(far));
  EXPECT_EQ(c.status, grasp::Infeasible::kUnreachable);
  EXPECT_GT(c.evaluations, 0);
  // Inside the table top: reachable, but the gripper body would be in the table.
  Pose sunk = Pose::Identity();
  sunk.translation() = Eigen::Vector3d(0.6, 0.0, 0.22);
  c = sel.select(fx.request(sunk));
  EXPECT_EQ(c.status, grasp::Infeasible::kCollision);
  // A floor on the singularity factors that no configuration meets.
  grasp::SelectorConfig strict;
  strict.constraints.singular_floor = 0.999;
  grasp::GraspSelector strict_sel(fx.model, fx.frames, &fx.clearance, strict);
  Pose ok = Pose::Identity();
  ok.translation() = Eigen::Vector3d(0.6, 0.1, 0.33);
  c = strict_sel.select(fx.request(ok));
  EXPECT_EQ(c.status, grasp::Infeasible::kSingular);
  // Malformed: no family.
  grasp::GraspRequest none;
  EXPECT_FALSE(sel.start(none));
}

TEST(GraspSelector, StepsNeverSpendMoreThanTheirBudget) {
  Fixture fx;
  robot::SplitMixRng rng(labmm::test::seed() + 40);
  const auto cases = labmm::test::case_count(12) / 3 + 1;
  for (std::uint64_t i = 0; i < cases; ++i) {
    const Pose T_o = table_pose(rng);
    for (const int budget : {1, 7, 25}) {
      grasp::GraspSelector sel(fx.model, fx.frames, &fx.clearance, manipulability_only());
      ASSERT_TRUE(sel.start(fx.request(T_o)));
      int steps = 0;
      int spent = 0;
      grasp::StepResult r = grasp::StepResult::kWorking;
      while (r == grasp::StepResult::kWorking) {
        r = sel.step(budget);
        const int now = sel.evaluations_spent();
        ASSERT_LE(now - spent, budget) << "step " << steps;
        spent = now;
        ASSERT_LT(++steps, 100000);
      }
      const grasp::GraspChoice& c = sel.result();
      ASSERT_TRUE(c.ok());
      EXPECT_EQ(c.evaluations, spent);
      fx.expect_constraints_met(sel, T_o, c);
      // A sliced selection replays its cut runs: it is the one run to completion, bit for bit.
      grasp::GraspSelector whole(fx.model, fx.frames, &fx.clearance, manipulability_only());
      const grasp::GraspChoice w = whole.select(fx.request(T_o));
      EXPECT_EQ(w.evaluations, c.evaluations) << "budget " << budget;
      EXPECT_EQ(0, std::memcmp(w.score.q_rad.data(), c.score.q_rad.data(), sizeof(double) * 6))
          << "budget " << budget;
    }
  }
}
