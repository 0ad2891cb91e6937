#include "labmm/core/robot/dh_model.hpp"

#include <cmath>
#include <numbers>

namespace labmm::core::robot {
namespace {
constexpr double kPi = std::numbers::pi;

ArmModel ur_model(std::string_view name, double d1, double a2, double a3, double d4, double d5,
                  double d6) {
  ArmModel m;
  m.name = name;
  m.dh.a_m = {0.0, a2, a3, 0.0, 0.0, 0.0};
  m.dh.d_m = {d1, 0.0, 0.0, d4, d5, d6};
  m.dh.alpha_rad = {kPi / 2.0, 0.0, 0.0, kPi / 2.0, -kPi / 2.0, 0.0};
  m.dh.theta_offset_rad = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  m.finalize();
  return m;
}
}  // namespace

void ArmModel::finalize() {
  for (int i = 0; i < kDof; ++i) {
    cos_alpha[i] = std::cos(dh.alpha_rad[i]);
    sin_alpha[i] = std::sin(dh.alpha_rad[i]);
  }
  // The analytic IK relies on exact zeros in the table; a calibrated table (non-zero deltas)
  // is solved by Newton refinement instead.
  const std::array<double, kDof> alpha_ur = {kPi / 2.0, 0.0, 0.0, kPi / 2.0, -kPi / 2.0, 0.0};
  bool ok = dh.a_m[0] == 0.0 && dh.d_m[1] == 0.0 && dh.d_m[2] == 0.0 && dh.a_m[3] == 0.0 &&
            dh.a_m[4] == 0.0 && dh.a_m[5] == 0.0;
  for (int i = 0; i < kDof; ++i) {
    ok = ok && dh.alpha_rad[i] == alpha_ur[i] && dh.theta_offset_rad[i] == 0.0;
  }
  nominal_ur = ok;
}

ArmModel ur5e_model() {
  return ur_model("ur5e", 0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996);
}

ArmModel ur5_model() {
  return ur_model("ur5", 0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823);
}

std::optional<ArmModel> model_by_name(std::string_view name) {
  if (name == "ur5e") return ur5e_model();
  if (name == "ur5") return ur5_model();
  return std::nullopt;
}

}  // namespace labmm::core::robot
