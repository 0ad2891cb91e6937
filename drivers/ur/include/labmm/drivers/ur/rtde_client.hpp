#pragma once
// RTDE client (30004), stepped without blocking: protocol version 2 with fallback to 1, the
// controller version (major >= 5: e-Series, 500 Hz; else CB3, 125 Hz), the output recipe (with
// `timestamp` added if missing), the input recipe, start, then streaming. The read path copies
// only the newest data package into a fixed buffer (a latest-value slot) and counts what it
// skipped; nothing allocates after construction.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/ur/rtde_codec.hpp"
#include "labmm/drivers/ur/rtde_recipe.hpp"
#include "labmm/drivers/ur/stream_buffer.hpp"

namespace labmm::drivers::ur {

struct RtdeClientConfig {
  std::string outputs =
      "timestamp,actual_q,actual_qd,target_q,actual_TCP_pose,robot_mode,safety_mode,speed_scaling,"
      "runtime_state";
  std::string inputs = "speed_slider_mask,speed_slider_fraction";  // empty: no input recipe
  double frequency_hz = 0.0;                                       // 0: the controller's maximum
  std::int64_t request_timeout_ns = 1'000'000'000;                 // every reply within 1 s
  std::int64_t data_timeout_ns = 500'000'000;  // streaming stalls longer than this: lost
};

enum class RtdeState : std::uint8_t {
  kClosed,
  kConnecting,
  kProtocolVersion,
  kControllerVersion,
  kSetupOutputs,
  kSetupInputs,
  kStarting,
  kStreaming,
  kFailed,
};

enum class RtdeError : std::uint8_t {
  kNone,
  kRefused,        // nobody listens on 30004 (controller down or not booted)
  kUnreachable,    // host unreachable / bad address
  kTimeout,        // a request got no reply within 1 s, or the stream stalled
  kClosed,         // the controller closed the connection
  kRejected,       // protocol version or START refused
  kFieldNotFound,  // NOT_FOUND in a recipe reply
  kInputInUse,     // IN_USE in the input recipe reply (another client owns it)
  kProtocol,       // malformed frame
};

const char* to_string(RtdeError e);

class RtdeClient {
 public:
  RtdeClient(core::runtime::ConnectableStream& stream, RtdeClientConfig config);

  // (Re)starts the handshake from scratch.
  void start(std::int64_t now_ns);
  void close();
  void step(std::int64_t now_ns);

  RtdeState state() const { return state_; }
  RtdeError error() const { return error_; }
  bool streaming() const { return state_ == RtdeState::kStreaming; }
  std::uint16_t protocol() const { return protocol_; }
  const rtde::ControllerVersion& controller_version() const { return version_; }
  double rate_hz() const { return rate_hz_; }
  const RtdeRecipe& outputs() const { return outputs_; }
  const RtdeRecipe& inputs() const { return inputs_; }

  // The newest output values (recipe order); `fresh` is set when a package arrived since the
  // last take_fresh().
  std::span<const std::byte> latest() const {
    return std::span<const std::byte>(latest_).first(outputs_.payload_bytes());
  }
  bool take_fresh() {
    const bool f = fresh_;
    fresh_ = false;
    return f;
  }
  std::uint64_t packages() const { return packages_; }
  std::uint64_t skipped() const { return skipped_; }
  std::int64_t last_package_ns() const { return last_package_ns_; }
  // The offending field name of a NOT_FOUND / IN_USE error.
  std::string_view error_field() const { return {error_field_.data(), error_field_len_}; }

  // Sends the whole input recipe; values in recipe order. False if not streaming or no room.
  bool send_inputs(std::span<const std::byte> values);

 private:
  void send(std::size_t n, std::int64_t now_ns);
  void fail(RtdeError e);
  void handle(const rtde::FrameView& f, std::int64_t now_ns);
  bool check_types(std::string_view types, const RtdeRecipe& r);

  core::runtime::ConnectableStream& stream_;
  RtdeClientConfig config_;
  RxBuffer rx_{16384};
  TxBuffer tx_{8192};
  std::array<std::byte, rtde::kMaxFrameBytes> scratch_{};
  std::array<std::byte, rtde::kMaxFrameBytes> latest_{};
  RtdeRecipe outputs_;
  RtdeRecipe inputs_;
  RtdeState state_ = RtdeState::kClosed;
  RtdeError error_ = RtdeError::kNone;
  std::uint16_t protocol_ = 2;
  rtde::ControllerVersion version_{};
  double rate_hz_ = 0.0;
  std::int64_t request_ns_ = 0;
  int unexpected_ = 0;
  bool fresh_ = false;
  std::uint64_t packages_ = 0;
  std::uint64_t skipped_ = 0;
  std::int64_t last_package_ns_ = 0;
  std::array<char, 64> error_field_{};
  std::size_t error_field_len_ = 0;
};

}  // namespace labmm::drivers::ur
