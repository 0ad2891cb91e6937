#pragma once
// How the emulated URScript opens its sockets to the PC: TCP clients in the standalone emulator,
// the client ends of in-memory channels in the simulation.
#include <cstdint>
#include <string_view>

#include "labmm/core/runtime/hal/connectable_stream.hpp"

namespace labmm::drivers::sim {

class StreamFactory {
 public:
  virtual ~StreamFactory() = default;
  // A closed client stream to host:port (owned by the factory), or nullptr if there is none.
  virtual core::runtime::ConnectableStream* client(std::string_view host, std::uint16_t port) = 0;
};

}  // namespace labmm::drivers::sim
