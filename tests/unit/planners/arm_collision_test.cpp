// The arm's capsule model in the lab scene: known free and colliding configurations, self
// collisions, and agreement between the boolean check and the clearance.
#include <gtest/gtest.h>

#include "labmm/planners/collision/arm_collision_checker.hpp"
#include "labmm/planners/collision/robot_link_frames.hpp"
#include "labmm/planners/motion/rng.hpp"
#include "labmm/test/test_options.hpp"

namespace col = labmm::planners::collision;
using col::JointVector;

namespace {

struct Fixture {
  col::CollisionWorld world{col::default_lab_scene()};
  col::ArmCapsuleModel model = col::ArmCapsuleModel::ur5e();
  col::RobotLinkFrames frames{labmm::core::robot::ur5e_model()};
  col::ArmCollisionChecker checker{world, model, frames};
};

JointVector joints(double a, double b, double c, double d, double e, double f) {
  JointVector q;
  q << a, b, c, d, e, f;
  return q;
}

}  // namespace

TEST(ArmCollision, UprightIsFree) {
  Fixture fx;
  EXPECT_TRUE(fx.checker.is_valid(joints(0, -1.5708, 0, -1.5708, 0, 0)));
  EXPECT_EQ(fx.checker.state_checks(), 1U);
}

TEST(ArmCollision, ReachingDownIntoTheTableCollides) {
  Fixture fx;
  // q1 = π points the arm along +x, over the table; shoulder down drives the wrist through it.
  const JointVector q = joints(3.1416, -0.3, 0.6, -1.8, -1.5708, 0);
  const col::CollisionReport r = fx.checker.report(q);
  ASSERT_TRUE(r.collision);
  ASSERT_GE(r.object, 0);
  EXPECT_EQ(fx.world.object_name(r.object).rfind("table", 0), 0U) << fx.world.object_name(r.object);
  EXPECT_FALSE(fx.checker.is_valid(q));
}

TEST(ArmCollision, FoldedElbowSelfCollides) {
  Fixture fx;
  // Elbow folded fully back: the forearm lies on the upper arm.
  const col::CollisionReport r = fx.checker.report(joints(0, -1.5708, 3.1, -1.5708, 0, 0));
  ASSERT_TRUE(r.collision);
  EXPECT_GE(r.other_capsule, 0);
}

TEST(ArmCollision, AdjacentLinksAreNeverPaired) {
  const col::ArmCapsuleModel model = col::ArmCapsuleModel::ur5e();
  for (const auto& [i, j] : model.self_pairs()) {
    EXPECT_GT(std::abs(model.capsule(i).link - model.capsule(j).link), 1);
  }
  EXPECT_FALSE(model.self_pairs().empty());
}

TEST(ArmCollision, BooleanAgreesWithClearance) {
  Fixture fx;
  labmm::planners::motion::Rng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(500);
  int valid = 0;
  for (std::uint64_t c = 0; c < cases; ++c) {
    JointVector q;
    for (int j = 0; j < 6; ++j) {
      q[j] = rng.uniform(-3.1416, 3.1416);
    }
    const bool ok = fx.checker.is_valid(q);
    const double clearance = fx.checker.clearance(q);
    valid += ok ? 1 : 0;
    // The world check adds a 10 mm margin, self checks none: valid implies clearance >= 0 (and
    // no capsule closer than the margin to the scene); clearance > margin implies valid.
    if (clearance > fx.checker.config().world_margin_m + 1e-9) {
      EXPECT_TRUE(ok) << "case " << c;
    }
    if (clearance == 0.0) {
      EXPECT_FALSE(ok) << "case " << c;
    }
  }
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, static_cast<int>(cases));
}

TEST(ArmCollision, HeldObjectAndOpeningChangeTheModel) {
  col::ToolGeometry tool;
  tool.holding = true;
  tool.gripper_opening_m = 0.0;
  const col::ArmCapsuleModel with = col::ArmCapsuleModel::ur5e(tool);
  const col::ArmCapsuleModel without = col::ArmCapsuleModel::ur5e();
  EXPECT_EQ(with.capsule_count(), without.capsule_count() + 1);
  col::RobotLinkFrames frames{labmm::core::robot::ur5e_model()};
  col::LinkFrames f;
  frames.link_frames(JointVector::Zero(), f);
  std::array<col::Capsule, col::ArmCapsuleModel::kMaxCapsules> a{};
  std::array<col::Capsule, col::ArmCapsuleModel::kMaxCapsules> b{};
  with.place(f, a.data());
  without.place(f, b.data());
  // Finger capsules (indices 9, 10) are closer together with the gripper closed.
  EXPECT_LT((a[9].a - a[10].a).norm(), (b[9].a - b[10].a).norm());
}
