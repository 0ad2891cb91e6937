#pragma once
// Time-optimal parameterisation of a joint-space path under per-joint velocity and acceleration
// limits, in the manner of Kunz & Stilman ("Time-Optimal Trajectory Generation for Path
// Following with Bounded Acceleration and Velocity", RSS 2012), written here from the paper:
//
//  1. The polyline becomes a differentiable path: each interior waypoint is replaced by a
//     circular arc tangent to both segments, its size limited by max_deviation_rad and by half
//     of each neighbouring segment (so blends never overlap). Reversals (and max_deviation 0)
//     keep the corner and the path stops there.
//  2. In the phase plane (s, ṡ) the limits give, at each s, a maximum ṡ (the velocity limit
//     curve: from the joint velocities, and from the accelerations, which need
//     q'·s̈ + q''·ṡ² within ±a for some s̈) and the admissible s̈ range.
//  3. The profile is the largest ṡ(s) under the limit curve reachable from rest and able to stop
//     at the end: a backward pass at maximum deceleration from the end, then a forward pass at
//     maximum acceleration capped by it. K&S integrate this with switching points; here it is
//     integrated on a fine grid in s (constant s̈ per cell, the grid includes every segment
//     boundary), which converges to the same profile and cannot miss a switching point.
//
// Limits are applied with a small safety factor so that sampled values stay within the nominal
// ones despite the grid. Building allocates (once per plan); sampling does not.
#include <vector>

#include "labmm/planners/motion/planner_types.hpp"

namespace labmm::planners::motion {

struct TrajectoryLimits {
  JointVector velocity_rad_s = JointVector::Constant(3.14159265358979323846);  // UR5e: π rad/s
  JointVector acceleration_rad_s2 = JointVector::Constant(4.0);
  double max_deviation_rad = 0.05;  // how far a blend may cut a corner
  double grid_step_rad = 1e-3;      // phase-plane grid along the path
  double safety_factor = 0.995;     // fraction of the limits used when integrating
};

struct TrajectorySample {
  double t_s = 0.0;
  JointVector q_rad = JointVector::Zero();
  JointVector qd_rad_s = JointVector::Zero();
  JointVector qdd_rad_s2 = JointVector::Zero();
};

class TimeOptimalTrajectory {
 public:
  // False when the path is empty or the limits are not positive.
  bool build(const Path& waypoints, const TrajectoryLimits& limits);

  double duration_s() const { return t_.empty() ? 0.0 : t_.back(); }
  double path_length_rad() const { return s_.empty() ? 0.0 : s_.back(); }
  // State at time t (clamped to [0, duration]).
  TrajectorySample sample(double t_s) const;
  // Samples every period_s from 0 to the end (the last sample at the duration itself): the
  // 500 Hz stream for the UR driver with period 0.002.
  std::vector<TrajectorySample> sample_uniform(double period_s) const;
  // The geometric path point at arc length s (for re-checking blends against collisions).
  JointVector position_at(double s_rad) const;

 private:
  struct Segment {
    bool circular = false;
    double s0 = 0.0;
    double length = 0.0;
    JointVector a = JointVector::Zero();  // linear: start; circular: centre
    JointVector u = JointVector::Zero();  // linear: direction; circular: x axis
    JointVector y = JointVector::Zero();  // circular: y axis
    double radius = 0.0;
  };
  void eval(const Segment& seg, double s, JointVector& q, JointVector& dq, JointVector& ddq) const;
  int segment_index(double s) const;

  std::vector<Segment> segments_;
  std::vector<double> s_;          // grid
  std::vector<int> cell_segment_;  // segment of each cell [s_k, s_k+1]
  std::vector<double> sd_;         // ṡ at each grid node
  std::vector<double> t_;          // time at each grid node
};

}  // namespace labmm::planners::motion
