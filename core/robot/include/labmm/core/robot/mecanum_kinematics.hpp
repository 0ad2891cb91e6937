#pragma once
// Mecanum base kinematics (the source paper's inverse Jacobian, Eq. n), in labmm's wheel order.
//
// Axes: x forward, y left, z up; omega counter-clockwise seen from above. A wheel's positive
// speed drives the robot forward (mirrored drives are handled by a per-drive sign in the driver,
// not here). The paper lists its rows as front-left, front-right, rear-right, rear-left; labmm's
// order everywhere is FL, FR, RL, RR, so rows 3 and 4 are swapped:
//
//   FL: (vx - vy - L w) / r      FR: (vx + vy + L w) / r
//   RL: (vx + vy - L w) / r      RR: (vx - vy + L w) / r
//
// with L = half track + half wheelbase. The forward map is the pseudo-inverse of that 4x3
// matrix: a least-squares body twist from four (possibly inconsistent, slipping) wheel speeds.
#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace labmm::core::robot {

// Wheel indices in labmm's order (devices 3, 5, 2, 4 on the Ridgeback).
inline constexpr std::size_t kFrontLeft = 0;
inline constexpr std::size_t kFrontRight = 1;
inline constexpr std::size_t kRearLeft = 2;
inline constexpr std::size_t kRearRight = 3;
inline constexpr std::size_t kWheelCount = 4;

struct MecanumGeometry {
  double wheel_radius_m = 0.0759;
  double half_track_m = 0.2755;     // half of 0.551 m
  double half_wheelbase_m = 0.319;  // half of 0.638 m
  // L of the paper: the lever arm of omega on each wheel's rolling direction.
  double lever_m() const { return half_track_m + half_wheelbase_m; }
};

struct BaseTwist {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double omega_radps = 0.0;
};

// Wheel angular speeds in rad/s, FL, FR, RL, RR.
using WheelSpeeds = std::array<double, kWheelCount>;

class MecanumKinematics {
 public:
  explicit MecanumKinematics(const MecanumGeometry& geometry = {});

  const MecanumGeometry& geometry() const { return geometry_; }
  // Rows FL, FR, RL, RR; columns vx, vy, omega. Units 1/m and 1 (times 1/r).
  const Eigen::Matrix<double, 4, 3>& inverse_jacobian() const { return inverse_jacobian_; }
  // The pseudo-inverse of inverse_jacobian().
  const Eigen::Matrix<double, 3, 4>& forward_jacobian() const { return forward_jacobian_; }

  // Wheel speeds (rad/s) that realise the body twist.
  WheelSpeeds wheel_speeds(const BaseTwist& twist) const;
  // The least-squares body twist of four wheel speeds (rad/s).
  BaseTwist twist(const WheelSpeeds& wheel_radps) const;

  // Scales all four speeds by one factor so none exceeds max_radps in magnitude, which keeps
  // the direction of motion (the ratios between wheels). Returns the factor applied (<= 1).
  // A non-positive or non-finite limit stops every wheel (factor 0).
  static double saturate(WheelSpeeds& wheel_radps, double max_radps);

 private:
  MecanumGeometry geometry_;
  Eigen::Matrix<double, 4, 3> inverse_jacobian_;
  Eigen::Matrix<double, 3, 4> forward_jacobian_;
};

}  // namespace labmm::core::robot
