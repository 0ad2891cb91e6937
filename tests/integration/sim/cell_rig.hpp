#pragma once
// A SimCell driven by the REAL drivers, as the controller's tasks drive them: UrDriver every 2 ms,
// BaseController every 20 ms, HandeDriver every 10 ms, each frame ending in a sleep on the cell's
// virtual clock (which steps the devices and the physics in lock-step).
#include <array>
#include <cmath>
#include <cstdint>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/drivers/can_wheels/base_controller.hpp"
#include "labmm/drivers/gripper/hande_driver.hpp"
#include "labmm/drivers/sim/world/sim_cell.hpp"
#include "labmm/drivers/ur/ur_driver.hpp"

namespace labmm::test {

struct CellRig {
  explicit CellRig(const drivers::sim::world::Scenario& s, std::uint64_t seed = 7)
      : cell(s, seed),
        ur(drivers::ur::UrDriverConfig{}, cell.ur_driver_streams()),
        base(cell.base_can(), cell.base_config()),
        gripper(cell.gripper_port(), drivers::gripper::HandeConfig{}) {}

  void frame() {
    const std::int64_t now = cell.clock().now_ns();
    ur.step(now);
    if (frames % 10 == 0) base.step(now);
    if (frames % 5 == 0) gripper.step(now);
    ++frames;
    cell.clock().sleep_until_ns(now + kFrameNs);
  }
  template <typename Pred>
  bool run_until(Pred pred, int max_frames) {
    for (int i = 0; i < max_frames; ++i) {
      if (pred()) return true;
      frame();
    }
    return pred();
  }
  void run(int n) {
    for (int i = 0; i < n; ++i) frame();
  }
  // Servoj from the actual joints to q_goal along a smooth ramp of `seconds`.
  void servo_to(const std::array<double, 6>& q_goal, double seconds) {
    const std::array<double, 6> q0 = ur.state().q_rad;
    const int n = static_cast<int>(seconds / 0.002);
    for (int k = 1; k <= n + 100; ++k) {
      const double s = std::min(1.0, static_cast<double>(k) / n);
      const double b = s * s * (3.0 - 2.0 * s);
      core::runtime::ArmSetpointMsg sp;
      sp.stamp_ns = cell.clock().now_ns();
      sp.mode = core::runtime::ArmControlMode::kServoj;
      sp.resume_count = ur.state().resume_count;
      for (std::size_t i = 0; i < 6; ++i) sp.q_rad[i] = q0[i] + (q_goal[i] - q0[i]) * b;
      ur.set_setpoint(sp);
      frame();
    }
  }

  static constexpr std::int64_t kFrameNs = 2'000'000;
  drivers::sim::world::SimCell cell;
  drivers::ur::UrDriver ur;
  drivers::can_wheels::BaseController base;
  drivers::gripper::HandeDriver gripper;
  std::uint64_t frames = 0;
};

// The IK solution nearest `near` for a flange pose in the arm's DH base frame.
inline bool nearest_ik(const core::robot::Pose& T, const std::array<double, 6>& near,
                       std::array<double, 6>& out) {
  const auto sol = core::robot::solve_ik(core::robot::ur5e_model(), T, near[5]);
  double best = 1e18;
  for (int k = 0; k < sol.count; ++k) {
    double d = 0.0;
    std::array<double, 6> q{};
    for (std::size_t i = 0; i < 6; ++i) {
      // the ±2π alias nearest the reference
      q[i] = near[i] + core::robot::wrap_to_pi(sol.q[k][static_cast<int>(i)] - near[i]);
      d += std::abs(q[i] - near[i]);
    }
    if (d < best) {
      best = d;
      out = q;
    }
  }
  return sol.count > 0;
}

}  // namespace labmm::test
