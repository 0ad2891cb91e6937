#pragma once
// The in-memory wiring between a UrDriver and a UrEmulator in one process: one MemoryChannel
// per port (robot ports served by the emulator, PC ports served by the driver) and the factory
// through which the emulated URScript "connects" to the PC's ports. Stepped by one thread, so a
// simulation run is deterministic and needs no ports.
#include <array>
#include <cstdint>
#include <memory>
#include <string_view>

#include "labmm/core/runtime/hal/memory_byte_stream.hpp"
#include "labmm/drivers/sim/ur_emulator/stream_factory.hpp"
#include "labmm/drivers/sim/ur_emulator/ur_emulator.hpp"

namespace labmm::drivers::sim {

class MemoryLink final : public StreamFactory {
 public:
  static constexpr std::uint16_t kReversePort = 50001;
  static constexpr std::uint16_t kScriptSenderPort = 50002;
  static constexpr std::uint16_t kTrajectoryPort = 50003;
  static constexpr std::uint16_t kScriptCommandPort = 50004;

  core::runtime::MemoryChannel dashboard{4096};
  core::runtime::MemoryChannel primary{1 << 17};
  core::runtime::MemoryChannel secondary{1 << 17};
  core::runtime::MemoryChannel rtde{1 << 16};
  core::runtime::MemoryChannel reverse{4096};
  core::runtime::MemoryChannel script_sender{1 << 16};
  core::runtime::MemoryChannel trajectory{1 << 14};
  core::runtime::MemoryChannel script_command{4096};

  // One client per robot port (the simulation has one driver).
  UrEmulatorStreams emulator_streams() {
    return {dashboard_slot_, primary_slot_, secondary_slot_, rtde_slot_, *this};
  }

  core::runtime::ConnectableStream* client(std::string_view, std::uint16_t port) override {
    switch (port) {
      case kReversePort:
        return &reverse.client();
      case kScriptSenderPort:
        return &script_sender.client();
      case kTrajectoryPort:
        return &trajectory.client();
      case kScriptCommandPort:
        return &script_command.client();
      default:
        return nullptr;
    }
  }

  // The controller going away: every robot-side port stops listening and drops its client.
  void shutdown_robot() {
    dashboard.shutdown_server();
    primary.shutdown_server();
    secondary.shutdown_server();
    rtde.shutdown_server();
    reverse.client().close();
    trajectory.client().close();
    script_command.client().close();
  }

 private:
  std::array<core::runtime::ConnectableStream*, 1> dashboard_slot_{&dashboard.server()};
  std::array<core::runtime::ConnectableStream*, 1> primary_slot_{&primary.server()};
  std::array<core::runtime::ConnectableStream*, 1> secondary_slot_{&secondary.server()};
  std::array<core::runtime::ConnectableStream*, 1> rtde_slot_{&rtde.server()};
};

}  // namespace labmm::drivers::sim
