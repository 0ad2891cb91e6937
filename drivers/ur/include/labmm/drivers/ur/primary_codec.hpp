#pragma once
// Primary interface (port 30001) packages: int32 size (whole package) + uint8 type. ROBOT_STATE
// is a list of sub-packages (uint32 len incl. 5-byte header + uint8 subtype); ROBOT_MESSAGE a
// timestamp, source, message type and body. Parsers are for the driver, writers for the
// emulator; both sides use the layouts of shared/specs/ur_protocol.md.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace labmm::drivers::ur::primary {

enum PackageType : std::uint8_t {
  kModbus = 5,
  kRobotState = 16,
  kRobotMessage = 20,
  kHmc = 22,
  kSafetySetupBroadcast = 23,
  kSafetyComplianceTolerances = 24,
  kProgramState = 25,
};

enum SubType : std::uint8_t {
  kRobotModeData = 0,
  kJointData = 1,
  kToolData = 2,
  kMasterboardData = 3,
  kCartesianInfo = 4,
  kKinematicsInfo = 5,
  kConfigurationData = 6,
};

enum MessageType : std::uint8_t {
  kVersion = 3,
  kSafetyMode = 5,
  kErrorCode = 6,
  kKey = 7,
  kRuntimeException = 10,
};

inline constexpr std::size_t kHeaderBytes = 5;
inline constexpr std::size_t kMaxFrameBytes = 1 << 16;

struct FrameView {
  std::uint8_t type = 0;
  std::span<const std::byte> payload;
};
enum class FrameResult : std::uint8_t { kNeedMore, kFrame, kInvalid };
FrameResult next_frame(std::span<const std::byte> buf, FrameView& frame, std::size_t& consumed);

struct RobotModeData {
  std::uint64_t timestamp = 0;
  bool real_robot_connected = false;
  bool real_robot_enabled = false;
  bool power_on = false;
  bool estopped = false;
  bool protective_stopped = false;
  bool program_running = false;
  bool program_paused = false;
  std::int8_t robot_mode = 0;
  std::uint8_t control_mode = 0;
  double target_speed_fraction = 0.0;
  double speed_scaling = 0.0;
  double target_speed_fraction_limit = 0.0;
};

struct ConfigurationData {
  std::array<double, 6> joint_min_rad{};
  std::array<double, 6> joint_max_rad{};
  std::array<double, 6> joint_vmax_rad_s{};
  std::array<double, 6> joint_amax_rad_s2{};
  double v_joint_default = 0.0;
  double a_joint_default = 0.0;
  double v_tool_default = 0.0;
  double a_tool_default = 0.0;
  double eq_radius = 0.0;
  std::array<double, 6> dh_a_m{};
  std::array<double, 6> dh_d_m{};
  std::array<double, 6> dh_alpha_rad{};
  std::array<double, 6> dh_theta_rad{};
  std::int32_t masterboard_version = 0;
  std::int32_t controller_box_type = 0;
  std::int32_t robot_type = 0;
  std::int32_t robot_sub_type = 0;
};

struct KinematicsInfo {
  std::array<std::uint32_t, 6> checksum{};
  std::array<double, 6> dh_theta_rad{};
  std::array<double, 6> dh_a_m{};
  std::array<double, 6> dh_d_m{};
  std::array<double, 6> dh_alpha_rad{};
  std::uint32_t calibration_status = 0;
};

// What one ROBOT_STATE package carried.
struct RobotState {
  bool has_mode = false;
  bool has_config = false;
  bool has_kinematics = false;
  RobotModeData mode;
  ConfigurationData config;
  KinematicsInfo kinematics;
};

struct RobotMessage {
  std::uint64_t timestamp = 0;
  std::int8_t source = 0;
  std::uint8_t type = 0;
  std::span<const std::byte> body;
};

struct VersionMessage {
  std::string_view project_name;
  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  std::int32_t bugfix = 0;
  std::int32_t build = 0;
  std::string_view build_date;
};

struct KeyMessage {
  std::int32_t code = 0;
  std::int32_t argument = 0;
  std::string_view title;
  std::string_view text;
};

struct ErrorCodeMessage {
  std::int32_t code = 0;
  std::int32_t argument = 0;
  std::int32_t level = 0;
  std::uint32_t data_type = 0;
  std::uint32_t data = 0;
  std::string_view text;
};

struct RuntimeExceptionMessage {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::string_view text;
};

// Parses every sub-package it knows (0, 5, 6); skips the others by their length. False when a
// length is inconsistent or a known sub-package is short.
bool parse_robot_state(std::span<const std::byte> payload, RobotState& out);
std::optional<RobotModeData> parse_robot_mode_data(std::span<const std::byte> body);
std::optional<ConfigurationData> parse_configuration_data(std::span<const std::byte> body);
std::optional<KinematicsInfo> parse_kinematics_info(std::span<const std::byte> body);
std::optional<RobotMessage> parse_robot_message(std::span<const std::byte> payload);
std::optional<VersionMessage> parse_version(std::span<const std::byte> body);
std::optional<KeyMessage> parse_key(std::span<const std::byte> body);
std::optional<ErrorCodeMessage> parse_error_code(std::span<const std::byte> body);
std::optional<RuntimeExceptionMessage> parse_runtime_exception(std::span<const std::byte> body);

// Writers (emulator side). Each returns the package size, 0 if it does not fit.
std::size_t write_robot_state(std::span<std::byte> out, const RobotModeData& mode,
                              const ConfigurationData* config, const KinematicsInfo* kinematics);
std::size_t write_version(std::span<std::byte> out, std::uint64_t timestamp,
                          const VersionMessage& v);
std::size_t write_key(std::span<std::byte> out, std::uint64_t timestamp, const KeyMessage& k);
std::size_t write_error_code(std::span<std::byte> out, std::uint64_t timestamp,
                             const ErrorCodeMessage& e);
std::size_t write_runtime_exception(std::span<std::byte> out, std::uint64_t timestamp,
                                    const RuntimeExceptionMessage& e);

}  // namespace labmm::drivers::ur::primary
