#pragma once
// RTDE (port 30004) frames: uint16 size (whole frame, 3-byte header included) + uint8 type +
// payload, big-endian. Writers fill a caller buffer and return the frame size (0 if it does not
// fit); parsers read a payload view and return nullopt when it is malformed. Used by both the
// driver (client side) and the emulator (controller side).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace labmm::drivers::ur::rtde {

enum PackageType : std::uint8_t {
  kRequestProtocolVersion = 86,  // 'V'
  kGetUrcontrolVersion = 118,    // 'v'
  kTextMessage = 77,             // 'M'
  kDataPackage = 85,             // 'U'
  kSetupOutputs = 79,            // 'O'
  kSetupInputs = 73,             // 'I'
  kStart = 83,                   // 'S'
  kPause = 80,                   // 'P'
};

inline constexpr std::size_t kHeaderBytes = 3;
inline constexpr std::size_t kMaxFrameBytes = 4096;

struct FrameView {
  std::uint8_t type = 0;
  std::span<const std::byte> payload;
};

enum class FrameResult : std::uint8_t { kNeedMore, kFrame, kInvalid };

// Finds the first whole frame at the start of buf. kInvalid: a size below the header or above
// kMaxFrameBytes (the stream is out of sync; reconnect).
FrameResult next_frame(std::span<const std::byte> buf, FrameView& frame, std::size_t& consumed);

struct ControllerVersion {
  std::uint32_t major = 0;
  std::uint32_t minor = 0;
  std::uint32_t bugfix = 0;
  std::uint32_t build = 0;
};

struct SetupReply {
  std::uint8_t recipe_id = 0;  // 0 for protocol v1 outputs (no id on the wire)
  std::string_view types;      // comma-separated type names (NOT_FOUND / IN_USE possible)
};

struct SetupOutputsRequest {
  double frequency_hz = 0.0;  // v2 only; 0 in v1
  std::string_view names;
};

struct DataPackage {
  std::uint8_t recipe_id = 0;
  std::span<const std::byte> values;
};

struct TextMessage {
  std::string_view message;
  std::string_view source;
  std::uint8_t level = 0;  // v2 warning level, v1 message type
};

// --- client -> controller ---
std::size_t write_request_protocol_version(std::span<std::byte> out, std::uint16_t version);
std::size_t write_get_urcontrol_version(std::span<std::byte> out);
std::size_t write_setup_outputs(std::span<std::byte> out, std::uint16_t protocol,
                                double frequency_hz, std::string_view names_csv);
std::size_t write_setup_inputs(std::span<std::byte> out, std::string_view names_csv);
std::size_t write_start(std::span<std::byte> out);
std::size_t write_pause(std::span<std::byte> out);
// A data package; with_id false only for protocol-v1 outputs from the controller.
std::size_t write_data_package(std::span<std::byte> out, bool with_id, std::uint8_t recipe_id,
                               std::span<const std::byte> values);

// --- controller -> client ---
std::size_t write_accepted(std::span<std::byte> out, std::uint8_t type, bool accepted);
std::size_t write_urcontrol_version(std::span<std::byte> out, const ControllerVersion& v);
std::size_t write_setup_reply(std::span<std::byte> out, std::uint8_t type, bool with_id,
                              std::uint8_t recipe_id, std::string_view types_csv);
std::size_t write_text_message(std::span<std::byte> out, std::uint16_t protocol,
                               std::string_view message, std::string_view source,
                               std::uint8_t level);

// --- parsers (payload only, header already removed) ---
std::optional<std::uint16_t> parse_protocol_version_request(std::span<const std::byte> payload);
std::optional<bool> parse_accepted(std::span<const std::byte> payload);
std::optional<ControllerVersion> parse_urcontrol_version(std::span<const std::byte> payload);
std::optional<SetupOutputsRequest> parse_setup_outputs_request(std::span<const std::byte> payload,
                                                               std::uint16_t protocol);
std::optional<SetupReply> parse_setup_reply(std::span<const std::byte> payload, bool with_id);
std::optional<DataPackage> parse_data_package(std::span<const std::byte> payload, bool with_id);
std::optional<TextMessage> parse_text_message(std::span<const std::byte> payload,
                                              std::uint16_t protocol);

// --- values inside a data package (offset from RtdeRecipe) ---
double read_double(std::span<const std::byte> values, std::size_t offset);
std::int32_t read_int32(std::span<const std::byte> values, std::size_t offset);
std::uint32_t read_uint32(std::span<const std::byte> values, std::size_t offset);
std::uint64_t read_uint64(std::span<const std::byte> values, std::size_t offset);
std::uint8_t read_uint8(std::span<const std::byte> values, std::size_t offset);
std::array<double, 6> read_vector6d(std::span<const std::byte> values, std::size_t offset);
std::array<double, 3> read_vector3d(std::span<const std::byte> values, std::size_t offset);

}  // namespace labmm::drivers::ur::rtde
