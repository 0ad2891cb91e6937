#include "labmm/planners/grasp/grasp_angles.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace labmm::planners::grasp {

GraspAngles grasp_angles(const Eigen::Matrix3d& R) {
  // The paper writes tan⁻¹ of a quotient; atan2 keeps the quadrant (r33 < 0 when the tool points
  // down, which a plain arctangent would fold).
  GraspAngles a;
  a.psi_rad = std::atan2(R(2, 1), R(2, 2));
  a.theta_rad = std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2)));
  a.phi_rad = std::atan2(R(1, 0), R(0, 0));
  return a;
}

Eigen::Matrix3d rotation_from_grasp_angles(const GraspAngles& a) {
  return (Eigen::AngleAxisd(a.phi_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(a.theta_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.psi_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace labmm::planners::grasp
