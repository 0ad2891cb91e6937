#pragma once
// Input parsing shared by the fk, ik and workspace commands: numbers lists, the model name and
// poses, each failure naming the option (the command then exits 2).
#include <stdexcept>
#include <string>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/types.hpp"

namespace labmm::firmware::robot_cli {

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `count` finite numbers separated by spaces or commas, else BadInput naming `option`.
std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& option);
// Six angles, each within ±2π rad (the range of every UR joint).
core::robot::Joints parse_joints(const std::string& text, const std::string& option);
// 16 numbers row-major; the last row must be 0 0 0 1, the rotation orthonormal (1e-6) and each
// coordinate of the position within ±kMaxPoseM.
inline constexpr double kMaxPoseM = 100.0;
core::robot::Pose parse_pose(const std::string& text, const std::string& option);
core::robot::ArmModel parse_model(const std::string& name);
std::vector<double> pose_to_row_major(const core::robot::Pose& T);

}  // namespace labmm::firmware::robot_cli
