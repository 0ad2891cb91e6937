#pragma once
// The non-blocking read and write of a connected TCP socket, shared by TcpClientStream and
// TcpServerStream so both ends report a peer's end the same way: an orderly close (recv() == 0)
// and a reset (ECONNRESET, EPIPE) are both kClosed, since nothing more will come either way and
// the caller reopens; any other failure is kError with its errno kept. TCP_QUICKACK is set again
// after each read because Linux clears it.
#include <span>

#include "labmm/core/runtime/hal/byte_stream.hpp"

namespace labmm::drivers::linux {

core::runtime::IoResult tcp_read_some(int fd, std::span<std::byte> out, int& last_errno);
core::runtime::IoResult tcp_write_some(int fd, std::span<const std::byte> in, int& last_errno);

}  // namespace labmm::drivers::linux
