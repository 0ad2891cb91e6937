// The trial scorer's grasp figures from hand-made truth: held_s counts only time with the object
// lifted ≥ 5 cm, between both fingers and reported by the gripper; success needs 2 s of it.
#include <gtest/gtest.h>

#include "mission/trial_scorer.hpp"

namespace ms = labmm::firmware::mission;
namespace sw = labmm::drivers::sim::world;

namespace {
sw::GroundTruth lifted(double lift_m, bool between_fingers) {
  sw::GroundTruth t;
  t.object_lift_m = lift_m;
  t.object_between_fingers = between_fingers;
  return t;
}

// 3 s of 1 kHz ticks with the same truth.
ms::TrialScore three_seconds(const sw::GroundTruth& truth, bool gripper_holding) {
  ms::TrialScorer s;
  for (int i = 0; i < 3000; ++i) s.on_tick(truth, gripper_holding, 0.001);
  return s.score();
}
}  // namespace

TEST(TrialScorer, AnObjectHeldBetweenTheFingersIsAGrasp) {
  const ms::TrialScore s = three_seconds(lifted(0.08, true), true);
  EXPECT_NEAR(s.held_s, 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(s.lift_m, 0.08);
  EXPECT_TRUE(s.grasp_success);
}

TEST(TrialScorer, AnObjectLiftedOutsideTheFingersIsNotHeld) {
  // The gripper reports a grip (its fingers closed on something) and the object is 8 cm up, but
  // not between the fingers: caught on the gripper's body, say. Neither held nor a success.
  const ms::TrialScore s = three_seconds(lifted(0.08, false), true);
  EXPECT_EQ(s.held_s, 0.0);
  EXPECT_EQ(s.lift_m, 0.0);
  EXPECT_FALSE(s.grasp_success);
}

TEST(TrialScorer, HeldTimeIsTheLongestUnbrokenStretch) {
  ms::TrialScorer s;
  for (int i = 0; i < 1500; ++i) s.on_tick(lifted(0.06, true), true, 0.001);
  s.on_tick(lifted(0.06, false), true, 0.001);  // slipped out of the fingers for one tick
  for (int i = 0; i < 1500; ++i) s.on_tick(lifted(0.06, true), true, 0.001);
  s.on_tick(lifted(0.06, true), false, 0.001);  // the gripper no longer reports it
  s.on_tick(lifted(0.04, true), true, 0.001);   // below the lift
  EXPECT_NEAR(s.score().held_s, 1.5, 1e-6);
  EXPECT_FALSE(s.score().grasp_success);
}
