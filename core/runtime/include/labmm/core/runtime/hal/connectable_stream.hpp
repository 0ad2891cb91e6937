#pragma once
// A ByteStream that can (re)open itself without blocking: a TCP client that connects to one
// configured peer, a TCP server that accepts at most one client, or an in-memory pipe end. The
// UR driver and the UR emulator step every channel through open_step() until it is connected,
// so a lost peer is re-opened from the cyclic task without a blocking connect() or accept().
#include <cstdint>

#include "labmm/core/runtime/hal/byte_stream.hpp"

namespace labmm::core::runtime {

enum class OpenStatus : std::uint8_t {
  kConnected,    // the stream is open: read_some / write_some move bytes
  kInProgress,   // connecting or listening; call open_step() again later
  kRefused,      // nobody listens at the peer (ECONNREFUSED); retry after a backoff
  kUnreachable,  // host or network unreachable, or the address is invalid
  kError,        // anything else (bind failed, ...)
};

class ConnectableStream : public ByteStream {
 public:
  // Starts or continues opening. Never blocks. Returns kConnected while the stream is open.
  virtual OpenStatus open_step() = 0;
};

}  // namespace labmm::core::runtime
