#pragma once
// The controller side of RTDE (30004): protocol version, controller version, output and input
// recipes answered with the official types (NOT_FOUND, IN_USE), start / pause, data packages at
// the requested rate, input packages written into the registers. One session per client;
// an input field one session's recipe holds is IN_USE for every other session. Bounded work
// per controller cycle (at most kFramesPerCycle requests handled, the rest waits), so a client
// flooding requests cannot hold the cycle or the other sessions' streams. idle_cycles() counts
// the cycles since the client sent or took a byte (UrEmulator closes idle sessions of a full
// port).
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/controller_io.hpp"
#include "labmm/drivers/ur/rtde_codec.hpp"
#include "labmm/drivers/ur/rtde_recipe.hpp"
#include "labmm/drivers/ur/stream_buffer.hpp"
#include "labmm/drivers/ur/wire.hpp"

namespace labmm::drivers::sim {

// Which input fields are taken: by an imaginary client (reserve) or by a session's recipe.
class RtdeInputOwners {
 public:
  void reserve(std::string name) { owners_.emplace_back(std::move(name), nullptr); }
  bool taken_by_other(std::string_view name, const void* session) const {
    return std::any_of(owners_.begin(), owners_.end(),
                       [&](const auto& o) { return o.first == name && o.second != session; });
  }
  void claim(std::string_view name, const void* session) {
    owners_.emplace_back(std::string(name), session);
  }
  void release(const void* session) {
    std::erase_if(owners_, [&](const auto& o) { return o.second == session; });
  }

 private:
  std::vector<std::pair<std::string, const void*>> owners_;
};

class RtdeServer {
 public:
  static constexpr int kFramesPerCycle = 32;

  RtdeServer(core::runtime::ConnectableStream& stream, ControllerIo& io,
             ur::rtde::ControllerVersion version, double max_rate_hz, RtdeInputOwners& owners);
  ~RtdeServer();
  // Input fields another (imaginary) client owns: SETUP_INPUTS naming them answers IN_USE.
  void reserve_input(std::string name) { owners_.reserve(std::move(name)); }
  // One controller cycle: serve requests, then stream if it is due. A free session takes a new
  // client only if may_accept.
  void step(bool may_accept = true);
  // Cycles since the client last sent a byte or took one.
  std::uint64_t idle_cycles() const { return idle_; }
  // Ends the session (the slot takes a new client afterwards).
  void close();
  bool streaming() const { return streaming_; }
  bool connected() const { return connected_; }
  std::uint64_t packages_sent() const { return sent_; }

 private:
  void handle(const ur::rtde::FrameView& f);
  void reply(std::size_t n);
  bool setup_reply(std::uint8_t type, bool with_id, std::uint8_t id, std::string_view types);
  void refuse_setup(std::uint8_t type, std::string_view why);
  void send_outputs();
  void write_value(ur::BeWriter& w, const ur::RtdeFieldRef& f);
  void apply_inputs(const ur::RtdeRecipe& r, std::span<const std::byte> values);
  void reset();

  core::runtime::ConnectableStream& stream_;
  ControllerIo& io_;
  ur::rtde::ControllerVersion version_;
  double max_rate_hz_;
  ur::RxBuffer rx_{8192};
  ur::TxBuffer tx_{65536};
  std::array<std::byte, ur::rtde::kMaxFrameBytes> scratch_{};
  RtdeInputOwners& owners_;
  std::uint16_t protocol_ = 1;
  ur::RtdeRecipe outputs_;
  std::array<ur::RtdeRecipe, 4> inputs_{};
  std::size_t input_count_ = 0;
  double rate_hz_ = 0.0;
  double send_phase_ = 0.0;
  bool streaming_ = false;
  bool connected_ = false;
  std::uint64_t sent_ = 0;
  std::uint64_t idle_ = 0;
};

}  // namespace labmm::drivers::sim
