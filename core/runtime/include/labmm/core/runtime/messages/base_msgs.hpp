#pragma once
// Topic payloads of the mobile base (drivers/can_wheels' base controller and its simulation).
// Trivially copyable, units in the names. Wheel arrays are in labmm's order FL, FR, RL, RR;
// the body frame is x forward, y left, z up, yaw counter-clockwise seen from above.
#include <array>
#include <cstdint>
#include <type_traits>

namespace labmm::core::runtime {

// The newest body-velocity command for the base. Stamped by its publisher with the one clock:
// the controller stops the base when the newest command is older than three control periods.
struct BaseCommandMsg {
  std::int64_t stamp_ns = 0;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double omega_radps = 0.0;
};

// The e-stop input and the explicit re-enable. An e-stop latches: the base stays stopped after
// the button is released until a re-enable request arrives (enable_requests counts up).
struct BaseSafetyMsg {
  std::int64_t stamp_ns = 0;
  bool estop_pressed = false;
  std::uint32_t enable_requests = 0;
};

enum class BaseMode : std::uint8_t {
  kIdle = 0,           // not started
  kConfiguring = 1,    // writing and verifying the drives' configuration (start-up, after a reset)
  kRunning = 2,        // set-points flow
  kEstop = 3,          // latched until re-enabled
  kBusOff = 4,         // the CAN controller is bus-off: waiting for the restart
  kLinkDown = 5,       // the interface is down (ENETDOWN): waiting to reopen
  kStaleFeedback = 6,  // a drive stopped answering: stopped until all answer, then reconfigure
  kFault = 7,          // configuration could not be verified: needs a re-enable
};

// Fault bits (BaseStateMsg::faults: the ones active now).
inline constexpr std::uint32_t kBaseFaultStaleFeedback = 1u << 0;
inline constexpr std::uint32_t kBaseFaultConfigFailed = 1u << 1;
inline constexpr std::uint32_t kBaseFaultBusOff = 1u << 2;
inline constexpr std::uint32_t kBaseFaultLinkDown = 1u << 3;
inline constexpr std::uint32_t kBaseFaultEstop = 1u << 4;
inline constexpr std::uint32_t kBaseFaultCommandTimeout = 1u << 5;  // host watchdog: stopping
inline constexpr std::uint32_t kBaseFaultDrive = 1u << 6;           // a drive reports fault flags

struct BaseStateMsg {
  std::int64_t stamp_ns = 0;
  BaseMode mode = BaseMode::kIdle;
  std::uint32_t faults = 0;
  std::array<double, 4> setpoint_radps{};      // what was sent, after saturation and limits
  std::array<double, 4> wheel_speed_radps{};   // measured, signs folded (+ drives forward)
  std::array<double, 4> wheel_position_rad{};  // measured, signs folded
  std::array<std::int64_t, 4> feedback_stamp_ns{};
  std::array<double, 4> current_a{};
  std::array<double, 4> bus_voltage_v{};
  std::array<double, 4> temperature_c{};
  std::array<std::uint8_t, 4> drive_fault_flags{};
  double saturation_scale = 1.0;  // 1: no wheel at its limit
  // Counters since start.
  std::uint32_t configurations = 0;  // completed (verified) configurations
  std::uint32_t verify_failures = 0;
  std::uint32_t power_cycles = 0;
  std::uint32_t bus_offs = 0;
  std::uint32_t link_downs = 0;
  std::uint32_t stale_faults = 0;
  std::uint32_t watchdog_stops = 0;
  std::uint32_t tx_dropped = 0;  // frames not sent (ENOBUFS, queue full)
  std::uint32_t rx_frames = 0;
};

// Odometry integrated from the drives' encoder positions.
struct BaseOdometryMsg {
  std::int64_t stamp_ns = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double vx_mps = 0.0;  // body frame, from the measured wheel speeds
  double vy_mps = 0.0;
  double omega_radps = 0.0;
};

static_assert(std::is_trivially_copyable_v<BaseCommandMsg>);
static_assert(std::is_trivially_copyable_v<BaseSafetyMsg>);
static_assert(std::is_trivially_copyable_v<BaseStateMsg>);
static_assert(std::is_trivially_copyable_v<BaseOdometryMsg>);

}  // namespace labmm::core::runtime
