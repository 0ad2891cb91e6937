// Canonical grasps: record/adapt round trip, the source's three angles and the symmetry family.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/jacobian.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/planners/grasp/grasp_angles.hpp"
#include "labmm/planners/grasp/grasp_family.hpp"
#include "labmm/planners/grasp/grasp_objective.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;
namespace grasp = labmm::planners::grasp;
using robot::Pose;

namespace {
constexpr double kPi = std::numbers::pi;

Pose random_pose(robot::SplitMixRng& rng) {
  const Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1),
                             rng.uniform(-1, 1));
  Pose T = Pose::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  return T;
}

double pose_error(const Pose& a, const Pose& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}
}  // namespace

TEST(GraspFamily, RecordThenAdaptReproducesTheDemonstratedGripperPose) {
  robot::SplitMixRng rng(labmm::test::seed());
  const auto cases = labmm::test::case_count(2000);
  for (std::uint64_t i = 0; i < cases; ++i) {
    const Pose T_o = random_pose(rng);
    const Pose T_b = random_pose(rng);
    const grasp::GraspFamily f = grasp::record_grasp(T_o, T_b);
    // T_g' = T_o · T_g gives T_b back at the demonstration pose ...
    ASSERT_LT(pose_error(grasp::adapt_grasp(T_o, f.T_object_tcp), T_b), 1e-12);
    ASSERT_LT(pose_error(grasp::grasp_pose(f, T_o, grasp::GraspParams{}), T_b), 1e-12);
    // ... and follows a moved object rigidly: the gripper keeps its pose relative to it.
    const Pose T_move = random_pose(rng);
    const Pose T_o2 = T_move * T_o;
    ASSERT_LT(pose_error(grasp::adapt_grasp(T_o2, f.T_object_tcp), T_move * T_b), 1e-12);
  }
}

TEST(GraspFamily, DefinedGraspApproachesAgainstTheNormal) {
  const grasp::GraspFamily f = grasp::define_grasp(0.01, 0.04, 0.12);
  EXPECT_TRUE(f.axial());
  EXPECT_EQ(f.copies(), 2);
  EXPECT_TRUE(f.yaw_continuous());
  EXPECT_NEAR(f.T_object_tcp.linear().determinant(), 1.0, 1e-12);
  EXPECT_LT((f.T_object_tcp.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  // The jaws close along the object's x axis: planners/collision's fingers sit on the flange's x.
  EXPECT_LT((f.T_object_tcp.linear().col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(f.T_object_tcp.translation().z(), -0.01, 1e-15);
  // The pre-grasp pose backs off along the approach: above the object by the stand-off.
  const Pose pre = grasp::pre_grasp_pose(f, f.T_object_tcp);
  EXPECT_NEAR(pre.translation().z(), -0.01 + 0.12, 1e-12);
  // Offset goes deeper along the approach.
  grasp::GraspParams p;
  p.offset_m = 0.005;
  EXPECT_NEAR(grasp::grasp_pose(f, Pose::Identity(), p).translation().z(), -0.015, 1e-12);
}

TEST(GraspAngles, MatchARotationBuiltFromKnownAngles) {
  robot::SplitMixRng rng(labmm::test::seed() + 1);
  const auto cases = labmm::test::case_count(2000);
  for (std::uint64_t i = 0; i < cases; ++i) {
    grasp::GraspAngles a;
    a.psi_rad = rng.uniform(-kPi, kPi);
    a.theta_rad = rng.uniform(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
    a.phi_rad = rng.uniform(-kPi, kPi);
    // R = Rz(φ)·Ry(θ)·Rx(ψ) written out by hand, independent of the library's builder.
    const double cf = std::cos(a.phi_rad), sf = std::sin(a.phi_rad);
    const double ct = std::cos(a.theta_rad), st = std::sin(a.theta_rad);
    const double cp = std::cos(a.psi_rad), sp = std::sin(a.psi_rad);
    Eigen::Matrix3d R;
    R << cf * ct, cf * st * sp - sf * cp, cf * st * cp + sf * sp,  //
        sf * ct, sf * st * sp + cf * cp, sf * st * cp - cf * sp,   //
        -st, ct * sp, ct * cp;
    ASSERT_LT((R - grasp::rotation_from_grasp_angles(a)).cwiseAbs().maxCoeff(), 1e-12);
    const grasp::GraspAngles b = grasp::grasp_angles(R);
    ASSERT_NEAR(b.psi_rad, a.psi_rad, 1e-9);
    ASSERT_NEAR(b.theta_rad, a.theta_rad, 1e-9);
    ASSERT_NEAR(b.phi_rad, a.phi_rad, 1e-9);
  }
}

TEST(GraspAngles, ToolPointingDownKeepsItsQuadrant) {
  // A top-down grasp has r33 = -1: ψ must come out as ±π, not 0 (a plain arctangent folds it).
  const grasp::GraspFamily f = grasp::define_grasp(0.0, 0.05, 0.1);
  const grasp::GraspAngles a = grasp::grasp_angles(f.T_object_tcp.linear());
  EXPECT_NEAR(std::abs(a.psi_rad), kPi, 1e-12);
  EXPECT_NEAR(a.theta_rad, 0.0, 1e-12);
}

TEST(GraspFamily, PiPeriodicYawGivesTheSameGraspSet) {
  // For a two-jaw axial grasp the member at yaw + π is the member at yaw with the tilt mirrored,
  // turned by π about the tool axis: the same jaws on the same contacts. The arm reaches it with
  // θ6 + π and every other joint, so every margin, unchanged.
  const robot::ArmModel model = robot::ur5e_model();
  const grasp::GraspFamily f = grasp::define_grasp(0.01, 0.05, 0.1);
  const Pose T_turn(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  robot::SplitMixRng rng(labmm::test::seed() + 2);
  const auto cases = labmm::test::case_count(2000);
  int compared = 0;
  for (std::uint64_t i = 0; i < cases; ++i) {
    Pose T_o = Pose::Identity();
    T_o.translation() = Eigen::Vector3d(rng.uniform(0.4, 0.7), rng.uniform(-0.3, 0.3), 0.3);
    T_o.rotate(Eigen::AngleAxisd(rng.uniform(-kPi, kPi), Eigen::Vector3d::UnitZ()));
    grasp::GraspParams p;
    p.yaw_rad = rng.uniform(-kPi, kPi);
    p.offset_m = rng.uniform(f.offset_min_m, f.offset_max_m);
    p.tilt_x_rad = rng.uniform(-0.15, 0.15);
    p.tilt_y_rad = rng.uniform(-0.15, 0.15);
    grasp::GraspParams mirrored = p;
    mirrored.yaw_rad += kPi;
    mirrored.tilt_x_rad = -p.tilt_x_rad;
    mirrored.tilt_y_rad = -p.tilt_y_rad;
    const Pose a = grasp::grasp_pose(f, T_o, p);
    const Pose b = grasp::grasp_pose(f, T_o, mirrored);
    ASSERT_LT(pose_error(b, a * T_turn), 1e-12);
    ASSERT_NEAR(grasp::yaw_from_copy_rad(f, mirrored.yaw_rad),
                grasp::yaw_from_copy_rad(f, p.yaw_rad), 1e-9);
    const robot::IkSolutions sa = robot::solve_ik(model, a);
    const robot::IkSolutions sb = robot::solve_ik(model, b);
    ASSERT_EQ(sa.count, sb.count);
    for (int k = 0; k < sa.count; ++k) {
      const auto& qa = sa.q[static_cast<std::size_t>(k)];
      const auto& qb = sb.q[static_cast<std::size_t>(k)];
      for (int j = 0; j < 5; ++j) ASSERT_NEAR(qa[j], qb[j], 1e-7);
      ASSERT_NEAR(std::abs(robot::wrap_to_pi(qb[5] - qa[5])), kPi, 1e-7);
      ASSERT_EQ(grasp::branch_of(model, qa), grasp::branch_of(model, qb));
      const double ma = std::abs(robot::singularity_margins(model, qa).det_j);
      const double mb = std::abs(robot::singularity_margins(model, qb).det_j);
      ASSERT_NEAR(ma, mb, 1e-9 * std::max(1.0, ma));
      ++compared;
    }
  }
  EXPECT_GT(compared, 0);
}

TEST(GraspFamily, RangesAndCopies) {
  grasp::GraspFamily f = grasp::define_grasp(0.0, 0.05, 0.1);
  f.yaw_half_range_rad = 0.2;
  EXPECT_FALSE(f.yaw_continuous());
  grasp::GraspParams p;
  p.yaw_rad = kPi + 0.15;  // near the second copy
  EXPECT_TRUE(grasp::params_within(f, p));
  p.yaw_rad = kPi / 2;
  EXPECT_FALSE(grasp::params_within(f, p));
  p.yaw_rad = 0.0;
  p.tilt_x_rad = 0.2;
  p.tilt_y_rad = 0.2;  // acos(cos² 0.2) ≈ 0.28 > 0.26
  EXPECT_FALSE(grasp::params_within(f, p));
  f.yaw_period_rad = 2 * kPi;
  EXPECT_EQ(f.copies(), 1);
  f.yaw_period_rad = kPi / 2;  // four-fold (a square lid)
  EXPECT_EQ(f.copies(), 4);
}
