#pragma once
// Topic payloads of the arm (UR driver). Trivially copyable, units in names.
#include <array>
#include <cstdint>
#include <type_traits>

namespace labmm::core::runtime {

// UR robot_mode (RTDE robot_mode, primary RobotModeData).
enum class ArmRobotMode : std::int8_t {
  kNoController = -1,
  kDisconnected = 0,
  kConfirmSafety = 1,
  kBooting = 2,
  kPowerOff = 3,
  kPowerOn = 4,
  kIdle = 5,
  kBackdrive = 6,
  kRunning = 7,
};

// UR safety_mode (RTDE safety_mode).
enum class ArmSafetyMode : std::int8_t {
  kNormal = 1,
  kReduced = 2,
  kProtectiveStop = 3,
  kRecovery = 4,
  kSafeguardStop = 5,
  kSystemEmergencyStop = 6,
  kRobotEmergencyStop = 7,
  kViolation = 8,
  kFault = 9,
};

// The newest arm state, published by the arm task every cycle.
struct ArmStateMsg {
  std::int64_t stamp_ns = 0;             // PC time the state was received
  double controller_time_s = 0.0;        // RTDE timestamp (controller uptime)
  std::uint64_t controller_cycle = 0;    // packages received since streaming started
  std::array<double, 6> q_rad{};         // actual_q
  std::array<double, 6> qd_rad_s{};      // actual_qd
  std::array<double, 6> target_q_rad{};  // target_q
  std::array<double, 6> tcp_pose{};      // actual_TCP_pose: x,y,z [m], rotation vector [rad]
  double speed_scaling = 0.0;            // 0..1
  ArmRobotMode robot_mode = ArmRobotMode::kDisconnected;
  ArmSafetyMode safety_mode = ArmSafetyMode::kNormal;
  bool rtde_connected = false;
  bool control_connected = false;  // the URScript program is connected on 50001
  bool program_running = false;
  std::uint32_t resume_count = 0;      // +1 each time control (re)starts from actual joints
  std::uint32_t skipped_packages = 0;  // RTDE packages overwritten before being read
};

enum class ArmControlMode : std::int8_t {
  kIdle = 0,
  kServoj = 1,
  kSpeedj = 2,
  kStop = -2,
};

// The setpoint the arm task writes every cycle.
struct ArmSetpointMsg {
  std::int64_t stamp_ns = 0;
  ArmControlMode mode = ArmControlMode::kIdle;
  std::uint32_t resume_count = 0;    // ArmStateMsg::resume_count the target was computed for
  std::array<double, 6> q_rad{};     // SERVOJ target
  std::array<double, 6> qd_rad_s{};  // SPEEDJ target
};

enum class ArmEventKind : std::uint8_t {
  kConnected,          // all channels up, control script running
  kDisconnected,       // a channel was lost; the driver is reconnecting
  kRobotModeChanged,   // value = new robot_mode
  kSafetyModeChanged,  // value = new safety_mode
  kProtectiveStop,     // safety mode entered PROTECTIVE_STOP
  kEmergencyStop,      // safety mode entered a SYSTEM/ROBOT_EMERGENCY_STOP
  kResumed,            // control resumed; setpoint re-initialised from actual joints
  kSetpointLimited,  // the commanded speed/acceleration exceeded the limits and was clamped (value
                     // = joint)
  kUnreachable,      // a connect attempt failed (value = port)
  kRtdeInputInUse,   // RTDE SETUP_INPUTS answered IN_USE
  kRtdeFieldNotFound,  // RTDE SETUP_OUTPUTS/INPUTS answered NOT_FOUND
  kProgramStopped,     // the external-control program ended
  kTrajectoryDone,     // a forwarded trajectory ended (value: 0 success, 1 canceled, 2 failure)
};

struct ArmEventMsg {
  std::int64_t stamp_ns = 0;
  ArmEventKind kind = ArmEventKind::kConnected;
  std::int32_t value = 0;
};

// The driver's events as its readers see them on a latest-value topic (arm task -> mission):
// counters since start, so a reader that wakes up less often than events come loses none, and
// the newest event itself. Published when an event arrives.
struct ArmEventsMsg {
  std::int64_t stamp_ns = 0;
  std::uint32_t events = 0;            // every event since start
  std::uint32_t disconnects = 0;       // kDisconnected
  std::uint32_t program_stops = 0;     // kProgramStopped
  std::uint32_t protective_stops = 0;  // kProtectiveStop
  std::uint32_t emergency_stops = 0;   // kEmergencyStop
  ArmEventMsg last{};
};

static_assert(std::is_trivially_copyable_v<ArmStateMsg>);
static_assert(std::is_trivially_copyable_v<ArmEventsMsg>);
static_assert(std::is_trivially_copyable_v<ArmSetpointMsg>);
static_assert(std::is_trivially_copyable_v<ArmEventMsg>);

}  // namespace labmm::core::runtime
