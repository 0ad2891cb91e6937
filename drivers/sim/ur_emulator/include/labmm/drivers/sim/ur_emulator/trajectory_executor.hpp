#pragma once
// The external-control program's trajectory thread: executes the points of the trajectory
// interface (50003) one after another and ends with a result (SUCCESS, CANCELED, FAILURE), as
// UR's program does:
// - a finite trajectory (START with its point count) or a stream (STREAM_START, then points as
//   they come, STREAM_END with the total count; a point not there within 0.5 s fails it);
// - MOVEJ points (and the joint-target MOVEL_JOINT / MOVEP_JOINT, executed in joint space):
//   time-parameterised (duration > 0: the motion takes that long) or velocity/acceleration
//   parameterised (duration 0: a trapezoidal profile whose leading joint runs at v and a, as
//   movej does; 0 for either means the controller's defaults, 1.05 rad/s and 1.4 rad/s²);
// - SPLINE points: cubic (position and velocity at the end) or quintic (and acceleration) over
//   the point's duration, continuing from the previous spline point's velocity/acceleration;
// - Cartesian targets (MOVEL, MOVEP, MOVEC, pose variants, OptimoveJ/L) are not emulated: the
//   trajectory fails at that point (the arm stops), as does an unknown motion or spline type.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "labmm/drivers/sim/ur_emulator/joint_model.hpp"
#include "labmm/drivers/ur/control_codec.hpp"

namespace labmm::drivers::sim {

class TrajectoryExecutor {
 public:
  static constexpr double kPointTimeoutS = 0.5;
  static constexpr double kDefaultJointSpeedRadS = 1.05;
  static constexpr double kDefaultJointAccelRadS2 = 1.4;

  // A finite trajectory of `points` points, starting at q.
  void start(std::int32_t points, const Joints& q);
  void stream_start(const Joints& q);
  // The stream ends after `total_points` points counted from STREAM_START.
  void stream_end(std::int32_t total_points);
  void push(const ur::control::TrajectoryPoint& p) { queue_.push_back(p); }
  bool active() const { return active_; }

  // One controller cycle: the joint setpoint for this cycle (hold the last one if none), and,
  // once the trajectory has ended, its result.
  std::optional<ur::control::TrajectoryResult> step(double dt_s, Joints& setpoint);
  // Cancels a running trajectory (its result is CANCELED).
  std::optional<ur::control::TrajectoryResult> cancel();
  // Why the last trajectory failed ("" if it did not).
  const std::string& failure() const { return failure_; }

 private:
  bool begin_segment(const ur::control::TrajectoryPoint& p);
  void sample(double t, Joints& q) const;
  std::optional<ur::control::TrajectoryResult> fail(std::string why);

  enum class Kind : std::uint8_t { kProfile, kCubic, kQuintic };
  bool active_ = false;
  bool streaming_ = false;
  std::int64_t points_left_ = 0;
  std::int64_t consumed_ = 0;
  std::deque<ur::control::TrajectoryPoint> queue_;
  bool in_segment_ = false;
  double waited_s_ = 0.0;
  double t_ = 0.0;
  // The segment: a profile s(t) in [0, 1] from q0_ to q1_ (trapezoid: accel time ta_, cruise
  // until T_ - ta_) or a polynomial per joint.
  Kind kind_ = Kind::kProfile;
  double T_ = 0.0;
  double ta_ = 0.0;
  Joints q0_{};
  Joints q1_{};
  std::array<std::array<double, 6>, 6> coef_{};  // [joint][power]
  Joints qd_{};                                  // velocity / acceleration where a spline ended
  Joints qdd_{};
  Joints hold_{};
  std::string failure_;
};

}  // namespace labmm::drivers::sim
