#include "labmm/drivers/linux/tcp_server_stream.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

#include "tcp_socket_io.hpp"

namespace labmm::drivers::linux {

using core::runtime::IoResult;
using core::runtime::IoStatus;
using core::runtime::OpenStatus;

TcpServerStream::TcpServerStream(std::string bind_host, std::uint16_t port)
    : host_(std::move(bind_host)), port_(port) {}

TcpServerStream::~TcpServerStream() {
  shutdown();
}

void TcpServerStream::close() {
  if (client_fd_ >= 0) {
    ::close(client_fd_);
  }
  client_fd_ = -1;
}

void TcpServerStream::shutdown() {
  close();
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
  }
  listen_fd_ = -1;
}

void TcpServerStream::refuse_extra_clients() {
  while (true) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      return;
    }
    ::close(fd);
    ++refused_;
    std::fprintf(
        stderr,
        "Connection attempt on port %u while maximum number of clients (1) is already connected\n",
        static_cast<unsigned>(port_));
  }
}

OpenStatus TcpServerStream::open_step() {
  if (listen_fd_ < 0) {
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(port_);
    if (inet_pton(AF_INET, host_.c_str(), &sa.sin_addr) != 1) {
      return OpenStatus::kUnreachable;  // the interface address must be numeric
    }
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) {
      last_errno_ = errno;
      return OpenStatus::kError;
    }
    const int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 ||
        ::listen(listen_fd_, 1) != 0) {
      last_errno_ = errno;
      ::close(listen_fd_);
      listen_fd_ = -1;
      return OpenStatus::kError;
    }
  }
  if (client_fd_ >= 0) {
    refuse_extra_clients();
    return OpenStatus::kConnected;
  }
  const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (fd < 0) {
    return OpenStatus::kInProgress;
  }
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  ::setsockopt(fd, IPPROTO_TCP, TCP_QUICKACK, &one, sizeof one);
  client_fd_ = fd;
  return OpenStatus::kConnected;
}

IoResult TcpServerStream::read_some(std::span<std::byte> out) {
  if (client_fd_ < 0) {
    return {0, IoStatus::kError};
  }
  return tcp_read_some(client_fd_, out, last_errno_);
}

IoResult TcpServerStream::write_some(std::span<const std::byte> in) {
  if (client_fd_ < 0) {
    return {0, IoStatus::kError};
  }
  return tcp_write_some(client_fd_, in, last_errno_);
}

}  // namespace labmm::drivers::linux
