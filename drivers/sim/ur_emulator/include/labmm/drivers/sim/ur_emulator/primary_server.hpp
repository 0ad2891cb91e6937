#pragma once
// The controller side of the primary (30001) and secondary (30002) interfaces: the VERSION
// message on connect, ROBOT_STATE (RobotModeData, KinematicsInfo, ConfigurationData) at 10 Hz,
// KEY messages for program start / stop, and URScript text in (reassembled across segments).
// One session per client. Bounded work per controller cycle: at most kReadBytesPerCycle of
// script text is read (the rest waits in the socket), so a flood cannot hold the cycle.
// idle_cycles() counts the cycles since the client sent or took a byte.
#include <array>
#include <cstdint>
#include <string>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/script_sink.hpp"
#include "labmm/drivers/ur/primary_codec.hpp"
#include "labmm/drivers/ur/stream_buffer.hpp"

namespace labmm::drivers::sim {

struct PrimaryIdentity {
  ur::primary::VersionMessage version;
  ur::primary::ConfigurationData config;
  ur::primary::KinematicsInfo kinematics;
};

class PrimaryServer {
 public:
  static constexpr std::size_t kReadBytesPerCycle = 4096;

  PrimaryServer(core::runtime::ConnectableStream& stream, ScriptSink& sink,
                const PrimaryIdentity& id);
  // One cycle: accept (a free session only if may_accept), read script text, send state when
  // due (every `state_every` cycles).
  void step(std::uint64_t cycle, std::uint64_t state_every, const ur::primary::RobotModeData& mode,
            bool may_accept = true);
  // Cycles since the client last sent a byte or took one.
  std::uint64_t idle_cycles() const { return idle_; }
  // Ends the session (the slot takes a new client afterwards).
  void close();
  void send_key(std::uint64_t ts, std::string_view title, std::string_view text);
  void send_runtime_exception(std::uint64_t ts, std::string_view text, std::uint32_t line = 0,
                              std::uint32_t column = 0);
  bool connected() const { return connected_; }

 private:
  void send(std::size_t n);
  core::runtime::ConnectableStream& stream_;
  ScriptAssembler assembler_;
  const PrimaryIdentity& id_;
  ur::TxBuffer tx_{1 << 16};
  std::array<std::byte, 8192> scratch_{};
  std::array<std::byte, 4096> rx_{};
  bool connected_ = false;
  std::uint64_t idle_ = 0;
};

}  // namespace labmm::drivers::sim
