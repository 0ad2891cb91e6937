#pragma once
// Messages on the PC-side servers the external-control URScript connects to: the reverse
// interface (50001, 8 x int32), trajectory points (50003, 21 x int32) and script commands
// (50004, 28 x int32), all big-endian, values scaled by 1e6 (MULT_JOINTSTATE, MULT_TIME).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace labmm::drivers::ur::control {

inline constexpr double kMultJointState = 1000000.0;
inline constexpr double kMultTime = 1000000.0;
inline constexpr std::size_t kReverseBytes = 32;
inline constexpr std::size_t kTrajectoryPointBytes = 84;
inline constexpr std::size_t kScriptCommandBytes = 112;
inline constexpr std::size_t kResultBytes = 4;

enum class ControlMode : std::int32_t {
  kStopped = -2,
  kUninitialized = -1,
  kIdle = 0,
  kServoj = 1,
  kSpeedj = 2,
  kForward = 3,
  kSpeedl = 4,
  kPose = 5,
  kFreedrive = 6,
  kToolInContact = 7,
  kTorque = 8,
};

enum class TrajectoryAction : std::int32_t {
  kCancel = -1,
  kNoop = 0,
  kStart = 1,
  kStreamStart = 2,
  kStreamEnd = 3
};
enum class TrajectoryResult : std::int32_t { kSuccess = 0, kCanceled = 1, kFailure = 2 };

struct ReverseMessage {
  std::int32_t read_timeout_ms = 0;  // timeout of the robot's NEXT read; 0 blocks forever
  std::array<double, 6> values{};    // q (SERVOJ), qd (SPEEDJ), ... x1e6 on the wire; FORWARD: [0]
                                     // action, [1] point count, unscaled
  ControlMode mode = ControlMode::kIdle;
};

struct TrajectoryPoint {
  std::array<double, 6> target{};
  std::array<double, 6> block2{};  // velocities, via point or q_near
  std::array<double, 6> block3{};  // accelerations, or [v, a, mode, 0, 0, 0]
  double duration_s = 0.0;
  double blend_radius_m = 0.0;   // or spline type (1 cubic, 2 quintic)
  std::int32_t motion_type = 0;  // 0 MOVEJ, 1 MOVEL, 2 MOVEP, 3 MOVEC, 51 SPLINE, ...
};

struct ScriptCommand {
  std::int32_t command = 0;       // 0 zero_ftsensor, 1 set_payload, ... 12 target payload
  std::array<double, 27> args{};  // arguments, unscaled
};

// The scaled integer of a value, saturated to int32 (a NaN maps to 0).
std::int32_t to_fixed(double v, double mult);

std::size_t write_reverse(std::span<std::byte> out, const ReverseMessage& m);
std::optional<ReverseMessage> parse_reverse(std::span<const std::byte> in);
std::size_t write_trajectory_point(std::span<std::byte> out, const TrajectoryPoint& p);
std::optional<TrajectoryPoint> parse_trajectory_point(std::span<const std::byte> in);
std::size_t write_script_command(std::span<std::byte> out, const ScriptCommand& c);
std::optional<ScriptCommand> parse_script_command(std::span<const std::byte> in);
std::size_t write_result(std::span<std::byte> out, std::int32_t result);
std::optional<std::int32_t> parse_result(std::span<const std::byte> in);

}  // namespace labmm::drivers::ur::control
