#pragma once
// The navigator (50 Hz, core 0, just before the wheels task): drives the base to the mission's
// goal pose (BaseGoalMsg) with a proportional controller on the odometry error (in the body
// frame, speed- and acceleration-limited), and commands zero once there so the base stands
// still while the arm works. Publishes the base command (read by the wheels task) and whether
// the base has arrived. Allocation-free.
#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/messages/base_msgs.hpp"
#include "labmm/core/runtime/messages/mission_msgs.hpp"

namespace labmm::firmware {

struct NavigatorLimits {
  double gain_per_s = 1.2;  // velocity per metre (and rad/s per rad) of error
  double max_speed_mps = 0.4;
  double max_omega_radps = 0.6;
  double accel_mps2 = 0.5;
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
