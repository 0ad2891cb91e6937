#include "commands/robot_cli.hpp"

#include <cmath>
#include <cstdlib>

namespace labmm::firmware::robot_cli {

std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& option) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() &&
           (std::isspace(static_cast<unsigned char>(text[pos])) != 0 || text[pos] == ',')) {
      ++pos;
    }
    if (pos >= text.size()) break;
    std::size_t end = pos;
    while (end < text.size() && std::isspace(static_cast<unsigned char>(text[end])) == 0 &&
           text[end] != ',') {
      ++end;
    }
    const std::string token = text.substr(pos, end - pos);
    char* stop = nullptr;
    const double v = std::strtod(token.c_str(), &stop);
    if (stop != token.c_str() + token.size()) {
      throw BadInput(option + ": '" + token + "' is not a number");
    }
    if (!std::isfinite(v)) {
      throw BadInput(option + ": number " + std::to_string(out.size() + 1) + " is not finite");
    }
    out.push_back(v);
    pos = end;
  }
  if (out.size() != count) {
    throw BadInput(option + ": expected " + std::to_string(count) + " numbers, got " +
                   std::to_string(out.size()));
  }
  return out;
}

core::robot::Joints parse_joints(const std::string& text, const std::string& option) {
  const auto v = parse_numbers(text, core::robot::kDof, option);
  constexpr double kTwoPi = 6.283185307179586;
  core::robot::Joints q;
  for (int i = 0; i < core::robot::kDof; ++i) {
    const double a = v[static_cast<std::size_t>(i)];
    if (!(std::abs(a) <= kTwoPi + 1e-9)) {
      throw BadInput(option + ": angle " + std::to_string(i + 1) + " (" + std::to_string(a) +
                     " rad) is outside ±2π rad");
    }
    q[i] = a;
  }
  return q;
}

core::robot::Pose parse_pose(const std::string& text, const std::string& option) {
  const auto v = parse_numbers(text, 16, option);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  }
  if (std::abs(M(3, 0)) > 1e-9 || std::abs(M(3, 1)) > 1e-9 || std::abs(M(3, 2)) > 1e-9 ||
      std::abs(M(3, 3) - 1.0) > 1e-9) {
    throw BadInput(option + ": the last row must be 0 0 0 1");
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0.0) {
    throw BadInput(option + ": the rotation part is not a rotation (orthonormal, det +1)");
  }
  for (int r = 0; r < 3; ++r) {
    if (!(std::abs(M(r, 3)) <= kMaxPoseM)) {
      throw BadInput(option + ": the position is more than 100 m from the base");
    }
  }
  core::robot::Pose T = core::robot::Pose::Identity();
  T.matrix() = M;
  return T;
}

core::robot::ArmModel parse_model(const std::string& name) {
  auto m = core::robot::model_by_name(name);
  if (!m) throw BadInput("--model: unknown model '" + name + "' (expected ur5e or ur5)");
  return *m;
}

std::vector<double> pose_to_row_major(const core::robot::Pose& T) {
  std::vector<double> v;
  v.reserve(16);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) v.push_back(T.matrix()(r, c));
  }
  return v;
}

}  // namespace labmm::firmware::robot_cli
