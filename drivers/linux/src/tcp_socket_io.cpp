#include "tcp_socket_io.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <cerrno>

namespace labmm::drivers::linux {

using core::runtime::IoResult;
using core::runtime::IoStatus;

namespace {
bool would_block(int e) {
  return e == EAGAIN || e == EWOULDBLOCK || e == EINTR;
}
bool peer_gone(int e) {
  return e == ECONNRESET || e == EPIPE;
}
}  // namespace

IoResult tcp_read_some(int fd, std::span<std::byte> out, int& last_errno) {
  const ssize_t n = ::recv(fd, out.data(), out.size(), MSG_DONTWAIT);
  if (n > 0) {
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_QUICKACK, &one, sizeof one);
    return {static_cast<std::size_t>(n), IoStatus::kOk};
  }
  if (n == 0) {
    // recv() of zero bytes returns 0 on an open socket too: only a non-empty read means EOF.
    return {0, out.empty() ? IoStatus::kWouldBlock : IoStatus::kClosed};
  }
  const int e = errno;
  if (would_block(e)) {
    return {0, IoStatus::kWouldBlock};
  }
  last_errno = e;
  return {0, peer_gone(e) ? IoStatus::kClosed : IoStatus::kError};
}

IoResult tcp_write_some(int fd, std::span<const std::byte> in, int& last_errno) {
  // MSG_NOSIGNAL: a write to a reset peer is EPIPE here, not a SIGPIPE that ends the process.
  const ssize_t n = ::send(fd, in.data(), in.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n >= 0) {
    return {static_cast<std::size_t>(n),
            n == 0 && !in.empty() ? IoStatus::kWouldBlock : IoStatus::kOk};
  }
  const int e = errno;
  if (would_block(e)) {
    return {0, IoStatus::kWouldBlock};
  }
  last_errno = e;
  return {0, peer_gone(e) ? IoStatus::kClosed : IoStatus::kError};
}

}  // namespace labmm::drivers::linux
