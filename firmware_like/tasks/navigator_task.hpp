#pragma once
// The navigator (50 Hz, core 0, just before the wheels task): drives the base to the mission's
// goal pose (BaseGoalMsg) on the odometry error (in the body frame): as fast as it can still
// stop at the goal within its acceleration limit, proportional in the last centimetres, and
// commands zero once there so the base stands still while the arm works. Publishes the base command
// (read by the wheels task) and whether the base has arrived. Allocation-free.
#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/base_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"

namespace labmm::firmware {

struct NavigatorLimits {
  // Near the goal: velocity per metre (and rad/s per rad) of error. The wheels see a command
  // ~40 ms after the odometry it answers (LET + CAN), so k·40 ms ≪ 1 keeps it well damped.
  double gain_per_s = 4.0;
  double max_speed_mps = 0.4;
  double max_omega_radps = 0.6;
  double accel_mps2 = 0.5;  // commands; braking plans with brake_mps2 (the wheels lag the command)
  double brake_mps2 = 0.3;  // well inside the Ridgeback's 1.5 m/s² (a lab floor, an arm aloft)
  double angular_accel_radps2 = 1.0;
  double arrived_m = 0.01;
  double arrived_rad = 0.01;
  double at_rest_mps = 0.01;
};

class NavigatorTask final : public core::runtime::CyclicTask {
 public:
  NavigatorTask(const core::runtime::Latest<core::runtime::BaseGoalMsg>& base_goal,
                const core::runtime::Latest<core::runtime::BaseOdometryMsg>& base_odometry,
                core::runtime::Latest<core::runtime::BaseCommandMsg>& base_command,
                core::runtime::Latest<core::runtime::BaseNavStatusMsg>& base_nav,
                NavigatorLimits limits = {});

  void step(const core::runtime::Tick& tick) override;

 private:
  core::runtime::LatestReader<core::runtime::BaseGoalMsg> base_goal_;
  core::runtime::LatestReader<core::runtime::BaseOdometryMsg> base_odometry_;
  core::runtime::LatestWriter<core::runtime::BaseCommandMsg> base_command_;
  core::runtime::LatestWriter<core::runtime::BaseNavStatusMsg> base_nav_;
  NavigatorLimits limits_;
  core::runtime::BaseGoalMsg goal_{};
  core::runtime::BaseOdometryMsg odom_{};
  core::runtime::BaseCommandMsg last_{};
};

}  // namespace labmm::firmware
