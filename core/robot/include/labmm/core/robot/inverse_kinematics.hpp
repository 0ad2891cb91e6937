#pragma once
// Analytic all-branch inverse kinematics of a UR arm (non-spherical wrist), computed in the order
// that is exact for this geometry:
//   1. wrist point p05 = p06 - d6·z6;
//   2. θ1 from p05 (two branches: shoulder left/right), the wrist point must lie at distance d4
//      along the joint-2 axis;
//   3. θ5 from z6·z1 = cos θ5 (two branches: wrist up/down);
//   4. θ6 from the x6, y6 components along z1 (divided by sin θ5);
//   5. the planar 2R problem for θ2, θ3 (two branches: elbow up/down) on joint 4's origin after
//      removing the d5, d6 offsets, then θ4 = θ234 - θ2 - θ3.
// (The source paper measures r_s from the base to the flange instead, which is wrong for a UR arm.)
//
// Singular poses never give NaN:
//   - wrist (|sin θ5| < kWristSingularSin): θ6 is taken from the caller's hint, the rest follows;
//   - shoulder (the wrist point within kShoulderSingularM of distance d4 from the joint-1 axis):
//     the two θ1 branches coincide and are returned once;
//   - elbow (|cos θ3| within kElbowSingularCos of 1): the two elbow branches coincide.
// Poses out of reach return status kUnreachable and no solution (never a guess).
#include <array>
#include <cstdint>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/types.hpp"

namespace labmm::core::robot {

enum class IkStatus : std::uint8_t {
  kOk,
  kUnreachable,
  kSingularWrist,     // |sin θ5| tiny: θ6 came from the hint
  kSingularShoulder,  // θ1 branches merged
  kSingularElbow,     // elbow branches merged (in at least one returned solution)
};

// "ok", "unreachable", "singular_wrist", "singular_shoulder", "singular_elbow".
const char* to_string(IkStatus status);

inline constexpr double kWristSingularSin = 1e-10;
inline constexpr double kShoulderSingularM = 1e-9;
inline constexpr double kElbowSingularCos = 1e-12;
// Rounding slack when a pose lies exactly on the reach boundary (|cos θ3| or d4/r slightly > 1).
inline constexpr double kReachSlack = 1e-9;

// Up to 8 branches, every joint in (-π, π], ordered shoulder (θ1) branch first, then wrist (θ5),
// then elbow (θ3 > 0 first); merged (singular) branches appear once.
struct IkSolutions {
  std::array<Joints, 8> q{};
  int count = 0;
  IkStatus status = IkStatus::kUnreachable;
};

// All branches for the flange pose T_dhbase_flange. q6_hint_rad is used only at a wrist
// singularity. Requires model.nominal_ur (a calibrated model: see calibrated_ik.hpp).
IkSolutions solve_ik(const ArmModel& model, const Pose& T_dhbase_flange, double q6_hint_rad = 0.0);

// Wraps an angle into (-π, π].
double wrap_to_pi(double angle_rad);

}  // namespace labmm::core::robot
