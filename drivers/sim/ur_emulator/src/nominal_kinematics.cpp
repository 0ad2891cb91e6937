#include "labmm/drivers/sim/ur_emulator/nominal_kinematics.hpp"

#include <cmath>
#include <numbers>

namespace labmm::drivers::sim {

DhParameters nominal_dh(ArmModel model) {
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  DhParameters dh;
  dh.alpha_rad = {kHalfPi, 0.0, 0.0, kHalfPi, -kHalfPi, 0.0};
  if (model == ArmModel::kUr5e) {
    dh.a_m = {0.0, -0.425, -0.3922, 0.0, 0.0, 0.0};
    dh.d_m = {0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996};
  } else {
    dh.a_m = {0.0, -0.425, -0.39225, 0.0, 0.0, 0.0};
    dh.d_m = {0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823};
  }
  return dh;
}

Joints dh_forward_pose(const DhParameters& dh, const Joints& q) {
  // T = prod_i Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), row-major 3x4.
  double t[3][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
  for (std::size_t i = 0; i < 6; ++i) {
    const double th = q[i] + dh.theta_rad[i];
    const double ct = std::cos(th);
    const double st = std::sin(th);
    const double ca = std::cos(dh.alpha_rad[i]);
    const double sa = std::sin(dh.alpha_rad[i]);
    const double a[3][4] = {{ct, -st * ca, st * sa, dh.a_m[i] * ct},
                            {st, ct * ca, -ct * sa, dh.a_m[i] * st},
                            {0.0, sa, ca, dh.d_m[i]}};
    double r[3][4];
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 4; ++col) {
        r[row][col] = t[row][0] * a[0][col] + t[row][1] * a[1][col] + t[row][2] * a[2][col] + (col == 3 ? t[row][3] : 0.0);
      }
    }
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 4; ++col) {
        t[row][col] = r[row][col];
      }
    }
  }
  // Rotation matrix -> rotation vector.
  const double tr = t[0][0] + t[1][1] + t[2][2];
  const double angle = std::acos(std::fmax(-1.0, std::fmin(1.0, (tr - 1.0) / 2.0)));
  double rx = 0.0;
  double ry = 0.0;
  double rz = 0.0;
  if (angle > 1e-9 && angle < std::numbers::pi - 1e-6) {
    const double k = angle / (2.0 * std::sin(angle));
    rx = (t[2][1] - t[1][2]) * k;
    ry = (t[0][2] - t[2][0]) * k;
    rz = (t[1][0] - t[0][1]) * k;
  } else if (angle >= std::numbers::pi - 1e-6) {
    // Near pi: the axis from the diagonal, signs from the off-diagonal terms.
    const double x = std::sqrt(std::fmax(0.0, (t[0][0] + 1.0) / 2.0));
    const double y = std::copysign(std::sqrt(std::fmax(0.0, (t[1][1] + 1.0) / 2.0)), t[0][1] + 1e-300);
    const double z = std::copysign(std::sqrt(std::fmax(0.0, (t[2][2] + 1.0) / 2.0)), t[0][2] + 1e-300);
    rx = x * angle;
    ry = y * angle;
    rz = z * angle;
  }
  return {t[0][3], t[1][3], t[2][3], rx, ry, rz};
}

}  // namespace labmm::drivers::sim
