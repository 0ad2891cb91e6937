#include "labmm/core/robot/inverse_kinematics.hpp"

#include <cmath>
#include <numbers>

namespace labmm::core::robot {
namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Adds one branch (θ1, θ5, θ6 fixed) and its elbow branches. The derivation (docs/robot.md):
// frame 1 has x1 = (c1, s1, 0), y1 = (0, 0, 1) and z1 = (s1, -c1, 0) (the joint-2 axis); joint 4's
// origin o4 = p05 + d5·y5 with y5 = s6·x6 + c6·y6, and x4 = c5·(c6·x6 - s6·y6) - s5·z6 gives
// θ234 in the plane of joints 2-4.
struct Axes {
  Eigen::Vector3d x6, y6, z6, p05;
};

void add_planar_branches(const ArmModel& m, const Axes& ax, double q1, double c1, double s1,
                         double q5, double c5, double s5, double q6, double c6, double s6,
                         IkSolutions& out, bool& elbow_singular) {
  const double d1 = m.dh.d_m[0];
  const double a2 = m.dh.a_m[1];
  const double a3 = m.dh.a_m[2];
  const double d5 = m.dh.d_m[4];
  const Eigen::Vector3d o4 = ax.p05 + d5 * (s6 * ax.x6 + c6 * ax.y6);
  const Eigen::Vector3d x4 = c5 * (c6 * ax.x6 - s6 * ax.y6) - s5 * ax.z6;
  const double q234 = std::atan2(x4.z(), c1 * x4.x() + s1 * x4.y());
  const double px = c1 * o4.x() + s1 * o4.y();
  const double py = o4.z() - d1;
  double c3 = (px * px + py * py - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
  if (std::abs(c3) > 1.0 + kReachSlack) return;  // this shoulder/wrist branch cannot reach
  const bool singular = std::abs(c3) >= 1.0 - kElbowSingularCos;
  if (singular) {
    c3 = c3 > 0.0 ? 1.0 : -1.0;
    elbow_singular = true;
  }
  const double s3_abs = singular ? 0.0 : std::sqrt(1.0 - c3 * c3);
  const double phi = std::atan2(py, px);
  const double q3_abs = std::atan2(s3_abs, c3);
  const double beta = std::atan2(a3 * s3_abs, a2 + a3 * c3);
  const int n_elbow = singular ? 1 : 2;
  for (int e = 0; e < n_elbow; ++e) {
    const double sign = e == 0 ? 1.0 : -1.0;
    const double q3 = sign * q3_abs;
    const double q2 = phi - sign * beta;
    Joints& q = out.q[static_cast<std::size_t>(out.count++)];
    q << wrap_to_pi(q1), wrap_to_pi(q2), wrap_to_pi(q3), wrap_to_pi(q234 - q2 - q3), wrap_to_pi(q5),
        wrap_to_pi(q6);
  }
}

}  // namespace

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::kOk:
      return "ok";
    case IkStatus::kUnreachable:
      return "unreachable";
    case IkStatus::kSingularWrist:
      return "singular_wrist";
    case IkStatus::kSingularShoulder:
      return "singular_shoulder";
    case IkStatus::kSingularElbow:
      return "singular_elbow";
  }
  return "unknown";
}

double wrap_to_pi(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  if (std::abs(angle_rad) > 8.0 * kPi) angle_rad = std::remainder(angle_rad, kTwoPi);
  while (angle_rad > kPi) angle_rad -= kTwoPi;
  while (angle_rad <= -kPi) angle_rad += kTwoPi;
  return angle_rad;
}

IkSolutions solve_ik(const ArmModel& m, const Pose& T, double q6_hint_rad) {
  IkSolutions out;
  if (!T.matrix().allFinite() || !std::isfinite(q6_hint_rad)) return out;
  const double d4 = m.dh.d_m[3];
  const double d6 = m.dh.d_m[5];
  Axes ax;
  ax.x6 = T.linear().col(0);
  ax.y6 = T.linear().col(1);
  ax.z6 = T.linear().col(2);
  ax.p05 = T.translation() - d6 * ax.z6;

  // θ1: p05·z1 = d4 with z1 = (s1, -c1, 0). Writing p05 = r(cos ψ, sin ψ): sin(θ1 - ψ) = d4/r,
  // cos(θ1 - ψ) = ±h/r, h = sqrt(r² - d4²) = |p05·x1|, the shoulder singularity factor.
  const double rx = ax.p05.x();
  const double ry = ax.p05.y();
  const double h2 = rx * rx + ry * ry - d4 * d4;
  if (h2 < -2.0 * d4 * kReachSlack) return out;  // wrist point inside the cylinder of radius d4
  const double h = h2 > 0.0 ? std::sqrt(h2) : 0.0;
  const bool shoulder_singular = h < kShoulderSingularM;
  const double psi = std::atan2(ry, rx);
  bool wrist_singular = false;
  bool elbow_singular = false;

  const int n_shoulder = shoulder_singular ? 1 : 2;
  for (int b1 = 0; b1 < n_shoulder; ++b1) {
    const double q1 = psi + std::atan2(d4, b1 == 0 ? h : -h);
    const double c1 = std::cos(q1);
    const double s1 = std::sin(q1);
    // θ5: z6 in frame 1 is (z6·x1, z6·y1, z6·z1) = (·, ·, cos θ5); |sin θ5| is the norm of the
    // other two components (more accurate than sqrt(1 - c²) near the singularity).
    const double c5 = s1 * ax.z6.x() - c1 * ax.z6.y();
    const double s5_abs = std::hypot(c1 * ax.z6.x() + s1 * ax.z6.y(), ax.z6.z());
    const double q5_abs = std::atan2(s5_abs, c5);
    if (s5_abs < kWristSingularSin) {
      // θ6 and θ234 turn about the same axis: θ6 from the hint, θ234 absorbs the rest.
      wrist_singular = true;
      add_planar_branches(m, ax, q1, c1, s1, q5_abs, c5, s5_abs, q6_hint_rad, std::cos(q6_hint_rad),
                          std::sin(q6_hint_rad), out, elbow_singular);
      continue;
    }
    // θ6: x6·z1 = c6·s5 and y6·z1 = -s6·s5. Flipping the sign of s5 turns θ6 by π.
    const double xz = s1 * ax.x6.x() - c1 * ax.x6.y();
    const double yz = s1 * ax.y6.x() - c1 * ax.y6.y();
    const double n = std::hypot(xz, yz);
    const double c6 = xz / n;
    const double s6 = -yz / n;
    const double q6 = std::atan2(s6, c6);
    add_planar_branches(m, ax, q1, c1, s1, q5_abs, c5, s5_abs, q6, c6, s6, out, elbow_singular);
    add_planar_branches(m, ax, q1, c1, s1, -q5_abs, c5, -s5_abs, q6 + kPi, -c6, -s6, out,
                        elbow_singular);
  }

  if (out.count == 0) {
    out.status = IkStatus::kUnreachable;
  } else if (wrist_singular) {
    out.status = IkStatus::kSingularWrist;
  } else if (shoulder_singular) {
    out.status = IkStatus::kSingularShoulder;
  } else if (elbow_singular) {
    out.status = IkStatus::kSingularElbow;
  } else {
    out.status = IkStatus::kOk;
  }
  return out;
}

}  // namespace labmm::core::robot
