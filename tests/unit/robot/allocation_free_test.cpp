// The functions meant for cyclic tasks allocate nothing: FK, IK (nominal and calibrated), branch
// selection, tracking, Jacobian, margins and link capsules. Counted by replacing global operator
// new for this binary (not a sanitizer test: the sanitizers replace it themselves).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "labmm/core/robot/branch_selection.hpp"
#include "labmm/core/robot/calibrated_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/robot/jacobian.hpp"
#include "labmm/core/robot/link_geometry.hpp"
#include "labmm/test/counting_allocator.hpp"

namespace robot = labmm::core::robot;

TEST(AllocationFree, CyclicKinematicsCallsDoNotAllocate) {
  const auto m = robot::ur5e_model();
  robot::DhCalibration c;
  c.delta_a_m[1] = 0.001;
  c.delta_theta_rad[2] = 0.001;
  const auto cal = robot::calibrated_model(m, c);
  const robot::ArmFrames frames;
  const robot::LinkGeometry geometry = robot::link_geometry_for(m);
  robot::Joints q;
  q << 0.4, -1.1, 1.2, -0.9, 1.0, 0.3;
  robot::IkTracker tracker(m, q, 0.2);
  double sink = 0.0;

  const auto before = labmm::test::allocation_count();
  for (int k = 0; k < 100; ++k) {
    q[0] += 0.001;
    const robot::Pose T = robot::fk_flange(m, q);
    const auto s = robot::solve_ik(m, T, q[5]);
    const auto sc = robot::solve_ik_calibrated(cal, m, robot::fk_flange(cal, q), q[5]);
    const auto nb = robot::nearest_branch(m, s, q, robot::default_branch_weights());
    const auto aliases = robot::aliases_within_limits(m, q);
    sink += static_cast<double>(tracker.update(T) == robot::IkTracker::Result::kOk);
    const robot::Jacobian J = robot::jacobian_tool(m, q, frames.T_flange_tcp.translation());
    sink += robot::manipulability(J) + robot::singularity_margins(m, q).det_j;
    sink += robot::joint_limit_margins(m, q).sum();
    robot::ArmCapsules caps;
    robot::arm_capsules(m, geometry, frames, q, caps);
    sink += caps[3].radius_m + nb.distance + sc.q[0][0] + aliases.q[1][0];
    sink += robot::fk_world(m, frames, robot::BasePose2d{1.0, 2.0, 0.3}, q, robot::Frame::kCamera)(
        0, 3);
  }
  EXPECT_EQ(labmm::test::allocation_count() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}
