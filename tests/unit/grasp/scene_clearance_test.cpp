// SceneClearance: the grasp's clearance from planners/collision's model. Where positive it equals
// plain ArmCollisionChecker queries (the full arm without the support, the arm without its fingers
// against the support) below its reach and is capped above it; in contact it is negative (the
// penetration); the support is the object under the grasped one; the fingers may touch the
// support but nothing else.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lab_clearance.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/planners/grasp/grasp_family.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;
namespace grasp = labmm::planners::grasp;
namespace col = labmm::planners::collision;
using robot::Pose;

namespace {
constexpr double kPi = std::numbers::pi;

Pose at(double x, double y, double z) {
  return Pose(Eigen::Translation3d(x, y, z));
}

int index_of(const col::Scene& s, const std::string& name) {
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    if (s.objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// The flange pose that puts the TCP at T_tcp.
Pose flange_for(const Pose& T_tcp) {
  return T_tcp * robot::ArmFrames{}.T_flange_tcp.inverse(Eigen::Isometry);
}
}  // namespace

TEST(SceneClearance, SupportIsTheObjectUnderTheGraspedOne) {
  labmm::test::LabClearance lab;
  lab.clearance.set_object(at(0.65, 0.0, 0.33));
  EXPECT_EQ(lab.clearance.support_object(), index_of(lab.scene, "table_top"));
  lab.clearance.set_object(at(0.62, -0.38, 0.47));  // on the balance (its top at 0.44)
  EXPECT_EQ(lab.clearance.support_object(), index_of(lab.scene, "balance"));
  lab.clearance.set_object(at(0.30, 0.0, 0.80));  // in the air
  EXPECT_EQ(lab.clearance.support_object(), -1);
}

TEST(SceneClearance, EqualsArmCollisionCheckerQueriesBelowItsReach) {
  // Configurations where the selector looks: IK solutions of tool-down poses over the table,
  // from touching it to well above it, and random configurations. Three set-ups: as used (self
  // distances credited with the margin), no credit (ArmCollisionChecker::clearance itself, with
  // the support exemption) and no self pairs (the scene alone: the only one that often exceeds
  // the reach, the wrist capsules being within 2 cm of each other at every configuration).
  labmm::test::LabClearance lab;
  grasp::SceneClearanceConfig plain_cfg;
  plain_cfg.self_credit_m = 0.0;
  labmm::test::LabClearance plain(col::default_lab_scene(), plain_cfg);
  grasp::SceneClearanceConfig world_cfg;
  world_cfg.self_collision = false;
  labmm::test::LabClearance world(col::default_lab_scene(), world_cfg);
  robot::SplitMixRng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(300);
  const double reach = lab.clearance.config().reach_m;
  int between = 0;  // 0 < clearance < reach: the exact narrow phase decided
  int capped = 0;
  int penetrating = 0;
  for (std::uint64_t i = 0; i < cases; ++i) {
    const Pose T_o = at(rng.uniform(0.5, 0.8), rng.uniform(-0.45, 0.45), 0.33);
    lab.clearance.set_object(T_o);
    plain.clearance.set_object(T_o);
    world.clearance.set_object(T_o);
    const int support = lab.clearance.support_object();  // the table, or an instrument around
    ASSERT_GE(support, 0);
    std::vector<robot::Joints> qs;
    Pose T_tcp = T_o * Pose(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
    T_tcp.rotate(Eigen::AngleAxisd(rng.uniform(-kPi, kPi), Eigen::Vector3d::UnitZ()));
    T_tcp.rotate(Eigen::AngleAxisd(rng.uniform(-0.3, 0.3), Eigen::Vector3d::UnitX()));
    T_tcp.translate(Eigen::Vector3d(0.0, 0.0, rng.uniform(-0.15, 0.03)));
    if (i % 4 == 0) {
      // Every fourth case the tool points horizontally at the flask from a few centimetres (the
      // flask is out of reach from above), so that its FCL mesh is measured at any --cases.
      T_tcp = at(rng.uniform(0.81, 0.83), rng.uniform(-0.27, -0.23), rng.uniform(0.36, 0.45)) *
              Pose(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY())) *
              Pose(Eigen::AngleAxisd(rng.uniform(-kPi, kPi), Eigen::Vector3d::UnitZ()));
    }
    const robot::IkSolutions sol = robot::solve_ik(lab.model, flange_for(T_tcp));
    for (int k = 0; k < sol.count; ++k) qs.push_back(sol.q[static_cast<std::size_t>(k)]);
    robot::Joints q;
    for (int j = 0; j < 6; ++j) q[j] = rng.uniform(-kPi, kPi);
    qs.push_back(q);
    // SceneClearance is signed (penetration below 0), the checker stops at 0.
    auto pos = [](double d) { return std::max(0.0, d); };
    for (const robot::Joints& qq : qs) {
      const double used = lab.independent_clearance(qq, support, 0.005);
      const double ours = lab.clearance.exact_clearance_m(qq);
      ASSERT_NEAR(pos(ours), used, 1e-12) << "case " << i;
      ASSERT_NEAR(pos(lab.clearance.clearance_m(qq)), std::min(used, reach), 1e-12);
      const double checker = lab.checker_clearance(qq, support, true);
      ASSERT_NEAR(pos(plain.clearance.exact_clearance_m(qq)), checker, 1e-12) << "case " << i;
      ASSERT_NEAR(pos(plain.clearance.clearance_m(qq)), std::min(checker, reach), 1e-12);
      const double scene_only = lab.checker_clearance(qq, support, false);
      ASSERT_NEAR(pos(world.clearance.exact_clearance_m(qq)), scene_only, 1e-12);
      ASSERT_NEAR(pos(world.clearance.clearance_m(qq)), std::min(scene_only, reach), 1e-12);
      between += used > 0.0 && used < reach ? 1 : 0;
      capped += scene_only >= reach ? 1 : 0;
      penetrating += ours < 0.0 ? 1 : 0;
    }
  }
  // Every regime was exercised (else the comparisons above prove little).
  EXPECT_GT(between, static_cast<int>(cases) / 10);
  EXPECT_GT(capped, static_cast<int>(cases) / 10);
  EXPECT_GT(penetrating, static_cast<int>(cases) / 10);
  EXPECT_GT(lab.clearance.stats().mesh_tests, 0U);  // the flask's FCL mesh was reached too
}

TEST(SceneClearance, FingersMayTouchTheSupportButNotTheirNeighbours) {
  // Tool down over the table, the TCP 10 mm above its top: the fingertips (5 mm past the TCP,
  // 9 mm radius) dip into the table, the gripper body (its end cap reaching the TCP) stays 10 mm
  // above it.
  col::Scene scene = col::default_lab_scene();
  const Pose T_o = at(0.65, 0.0, 0.33);
  const Pose T_tcp = at(0.65, 0.0, 0.31) * Pose(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
  labmm::test::LabClearance lab(scene);
  const robot::IkSolutions sol = robot::solve_ik(lab.model, flange_for(T_tcp));
  ASSERT_GT(sol.count, 0);
  lab.clearance.set_object(T_o);
  // The branch that keeps the forearm out of the table (elbow up).
  robot::Joints q = sol.q[0];
  double exempt = -1.0;
  for (int k = 0; k < sol.count; ++k) {
    const double d = lab.clearance.exact_clearance_m(sol.q[static_cast<std::size_t>(k)]);
    if (d > exempt) {
      exempt = d;
      q = sol.q[static_cast<std::size_t>(k)];
    }
  }
  exempt = lab.clearance.exact_clearance_m(q);
  EXPECT_EQ(lab.clearance.object_name(lab.clearance.witness().object), "table_top");
  EXPECT_EQ(lab.clearance.arm().capsule(lab.clearance.witness().capsule).name, "gripper");
  EXPECT_GT(exempt, 0.005);
  EXPECT_LT(exempt, 0.0125);
  lab.clearance.set_support(-1);  // no exemption: the fingers are in the table, 9 + 5 - 10 mm
  EXPECT_NEAR(lab.clearance.exact_clearance_m(q), -0.004, 1e-3);
  EXPECT_TRUE(lab.clearance.is_contact_capsule(lab.clearance.witness().capsule));
  EXPECT_EQ(lab.clearance.object_name(lab.clearance.witness().object), "table_top");

  // A low tray rim 30 mm beside the object's axis, along the jaws (tool x = base x here): the
  // finger on that side is in it, exemption or not; the body clears its top.
  scene.objects.push_back(col::make_box("tray_rim", {0.71, 0.0, 0.31}, {0.06, 0.12, 0.02}));
  labmm::test::LabClearance tray(scene);
  tray.clearance.set_object(T_o);
  EXPECT_EQ(tray.clearance.object_name(tray.clearance.support_object()), "table_top");
  EXPECT_LT(tray.clearance.exact_clearance_m(q), 0.0);
  EXPECT_TRUE(tray.clearance.is_contact_capsule(tray.clearance.witness().capsule));
  EXPECT_EQ(tray.clearance.object_name(tray.clearance.witness().object), "tray_rim");
}
