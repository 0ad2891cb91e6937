#include "labmm/drivers/linux/tcp_client_stream.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "tcp_socket_io.hpp"

namespace labmm::drivers::linux {

using core::runtime::IoResult;
using core::runtime::IoStatus;
using core::runtime::OpenStatus;

TcpClientStream::TcpClientStream(std::string host, std::uint16_t port)
    : host_(std::move(host)), port_(port) {
  in_addr a{};
  if (inet_pton(AF_INET, host_.c_str(), &a) == 1) {
    addr_be_ = a.s_addr;
    resolved_ = true;
    return;
  }
  // A name: resolved once here (it may block), never on the cyclic path.
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(host_.c_str(), nullptr, &hints, &res) == 0 && res != nullptr) {
    addr_be_ = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr.s_addr;
    resolved_ = true;
    freeaddrinfo(res);
  }
}

TcpClientStream::~TcpClientStream() {
  close();
}

void TcpClientStream::close() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
  fd_ = -1;
  connecting_ = connected_ = false;
}

OpenStatus TcpClientStream::open_step() {
  if (connected_) {
    return OpenStatus::kConnected;
  }
  if (!resolved_) {
    return OpenStatus::kUnreachable;
  }
  if (!connecting_) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) {
      last_errno_ = errno;
      return OpenStatus::kError;
    }
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::setsockopt(fd_, IPPROTO_TCP, TCP_QUICKACK, &one, sizeof one);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(port_);
    sa.sin_addr.s_addr = addr_be_;
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) == 0) {
      connected_ = true;
      return OpenStatus::kConnected;
    }
    if (errno != EINPROGRESS) {
      last_errno_ = errno;
      close();
      return last_errno_ == ECONNREFUSED ? OpenStatus::kRefused : OpenStatus::kUnreachable;
    }
    connecting_ = true;
  }
  // Poll the pending connect without blocking: writable means done, SO_ERROR says how.
  int err = 0;
  socklen_t len = sizeof err;
  sockaddr_in peer{};
  socklen_t plen = sizeof peer;
  if (::getpeername(fd_, reinterpret_cast<sockaddr*>(&peer), &plen) == 0) {
    connecting_ = false;
    connected_ = true;
    return OpenStatus::kConnected;
  }
  ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
  if (err == 0 || err == EINPROGRESS || err == EALREADY) {
    return OpenStatus::kInProgress;
  }
  last_errno_ = err;
  close();
  return err == ECONNREFUSED ? OpenStatus::kRefused : OpenStatus::kUnreachable;
}

IoResult TcpClientStream::read_some(std::span<std::byte> out) {
  if (!connected_) {
    return {0, IoStatus::kError};
  }
  return tcp_read_some(fd_, out, last_errno_);
}

IoResult TcpClientStream::write_some(std::span<const std::byte> in) {
  if (!connected_) {
    return {0, IoStatus::kError};
  }
  return tcp_write_some(fd_, in, last_errno_);
}

}  // namespace labmm::drivers::linux
