// The NLopt grasp selection in planners/collision's lab scene: better than the canonical grasp,
// constraints always met (the clearance checked again with plain ArmCollisionCheckers), the same
// seed gives the same choice, small object motion keeps the branch, infeasible requests say why,
// a family blocked by an instrument is refused or another family taken, and a step never spends
// more than its evaluation budget.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>

#include "lab_clearance.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/planners/grasp/grasp_selector.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;
namespace grasp = labmm::planners::grasp;
using robot::Pose;

namespace {
constexpr double kPi = std::numbers::pi;

// An object on the lab table in front of the arm (its face 0.03 m above the table top), in the
// free strip between the balance (y < -0.28) and the hotplate (y > 0.25), with room to move.
Pose table_pose(robot::SplitMixRng& rng) {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(rng.uniform(0.55, 0.75), rng.uniform(-0.12, 0.10), 0.33);
  T.rotate(Eigen::AngleAxisd(rng.uniform(-0.08, 0.08), Eigen::Vector3d::UnitX()));
  T.rotate(Eigen::AngleAxisd(rng.uniform(-kPi, kPi), Eigen::Vector3d::UnitZ()));
  return T;
}

struct Fixture {
  explicit Fixture(
      labmm::planners::collision::Scene scene = labmm::planners::collision::default_lab_scene())
      : lab(std::move(scene)) {}

  robot::ArmModel model = robot::ur5e_model();
  robot::ArmFrames frames;
  labmm::test::LabClearance lab;
  grasp::SceneClearance& clearance = lab.clearance;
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
    clearance.set_object(T_o);
    EXPECT_GE(lab.independent_clearance(c.score.q_rad, clearance.support_object()),
              sel.config().constraints.min_clearance_m);
    EXPECT_GE(c.clearance_m, sel.config().constraints.min_clearance_m);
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

TEST(GraspSelector, HysteresisHoldsTheBranchWhereBranchesTie) {
  // With no distance term, elbow-up and elbow-down tie exactly (same |det J|) and other branches
  // come close: a fresh selection each frame may hop between them as the object creeps. While
  // following, the hysteresis keeps the branch it had. The control (fresh selections) must hop
  // at least once over the cases, or this test would prove nothing.
  Fixture fx;
  grasp::SelectorConfig cfg = manipulability_only();
  grasp::GraspSelector follow(fx.model, fx.frames, &fx.clearance, cfg);
  grasp::GraspSelector fresh(fx.model, fx.frames, &fx.clearance, cfg);
  robot::SplitMixRng rng(labmm::test::seed() + 35);
  const auto cases = labmm::test::case_count(12) / 2 + 1;
  int fresh_hops = 0;
  for (std::uint64_t i = 0; i < cases; ++i) {
    Pose T_o = table_pose(rng);
    follow.reset_follow();
    grasp::GraspChoice c = follow.select(fx.request(T_o));
    ASSERT_TRUE(c.ok());
    const int branch = c.branch;
    int fresh_branch = c.branch;
    const double dx = rng.uniform(-0.003, 0.003);
    const double dyaw = rng.uniform(-2.0, 2.0) * kPi / 180.0;
    for (int frame = 0; frame < 20; ++frame) {
      T_o.pretranslate(Eigen::Vector3d(dx, 0.0, 0.0));
      T_o.rotate(Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()));
      grasp::GraspRequest req = fx.request(T_o);
      req.follow = true;
      c = follow.select(req);
      ASSERT_TRUE(c.ok());
      ASSERT_EQ(c.branch, branch) << "case " << i << " frame " << frame;
      const grasp::GraspChoice f = fresh.select(fx.request(T_o));
      ASSERT_TRUE(f.ok());
      if (f.branch != fresh_branch) ++fresh_hops;
      fresh_branch = f.branch;
      // Holding the branch costs at most the hysteresis (10 % in manipulability).
      EXPECT_GT(c.score.objective, f.score.objective - cfg.hysteresis - 1e-9);
    }
  }
  EXPECT_GT(fresh_hops, 0);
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

TEST(GraspSelector, AFamilyBlockedByAnInstrumentIsRefusedOrAnotherTaken) {
  // A fixed two-jaw grasp (no tilt, no offset, yaw within ±0.1 rad of its two copies) of an
  // object whose x axis points at a low tray rim 30 mm beside its axis: in either copy one finger
  // is in the rim. The same grasp turned by 90° (jaws along y) clears it; the gripper body
  // clears the rim's top either way.
  robot::SplitMixRng rng(labmm::test::seed() + 50);
  const auto cases = labmm::test::case_count(12) / 3 + 1;
  for (std::uint64_t i = 0; i < cases; ++i) {
    const double x = rng.uniform(0.58, 0.72);
    const double y = rng.uniform(-0.1, 0.08);
    const double yaw = rng.uniform(-kPi, kPi);
    Pose T_o = Pose(Eigen::Translation3d(x, y, 0.33)) *
               Pose(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    labmm::planners::collision::Scene scene = labmm::planners::collision::default_lab_scene();
    labmm::planners::collision::SceneObject rim = labmm::planners::collision::make_box(
        "tray_rim", Eigen::Vector3d::Zero(), Eigen::Vector3d(0.06, 0.12, 0.02));
    rim.pose = T_o * Pose(Eigen::Translation3d(0.06, 0.0, -0.02));  // x 0.03..0.09, z 0.30..0.32
    scene.objects.push_back(rim);

    grasp::GraspFamily along_x = grasp::define_grasp(0.01, 0.05, 0.10);
    along_x.yaw_half_range_rad = 0.1;
    along_x.tilt_tolerance_rad = 0.0;
    along_x.offset_min_m = along_x.offset_max_m = 0.0;
    grasp::GraspFamily along_y = along_x;
    along_y.T_object_tcp =
        Pose(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ())) * along_x.T_object_tcp;
    const std::array<grasp::GraspFamily, 2> both{along_x, along_y};

    Fixture clear_fx;  // control: without the rim the x family is fine
    Fixture fx(scene);
    grasp::GraspRequest req = fx.request(T_o);
    req.families = &along_x;

    grasp::GraspSelector control(clear_fx.model, clear_fx.frames, &clear_fx.clearance);
    ASSERT_TRUE(control.select(req).ok()) << "case " << i;

    grasp::GraspSelector sel(fx.model, fx.frames, &fx.clearance);
    const grasp::GraspChoice refused = sel.select(req);
    EXPECT_EQ(refused.status, grasp::Infeasible::kCollision) << "case " << i;
    EXPECT_EQ(fx.clearance.object_name(fx.clearance.support_object()), "table_top");

    req.families = both.data();
    req.family_count = 2;
    const grasp::GraspChoice c = sel.select(req);
    ASSERT_TRUE(c.ok()) << "case " << i;
    EXPECT_EQ(c.family, 1);
    fx.family = along_y;
    fx.expect_constraints_met(sel, T_o, c);
  }
}
