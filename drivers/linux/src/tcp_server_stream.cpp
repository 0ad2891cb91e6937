#include "labmm/drivers/linux/tcp_server_stream.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>

#include "tcp_socket_io.hpp"

namespace labmm::drivers::linux {

using core::runtime::IoResult;
using core::runtime::IoStatus;
using core::runtime::OpenStatus;

namespace {

// True if the peer has shut down its side or the connection failed (its last bytes may still
// be unread): the client is leaving, so a newcomer is not refused on its account.
bool peer_leaving(int fd) {
  pollfd p{fd, POLLRDHUP, 0};
  return ::poll(&p, 1, 0) == 1 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0;
}

}  // namespace

TcpServerStream::TcpServerStream(std::string bind_host, std::uint16_t port,
                                 std::string allowed_peer)
    : owned_(std::make_unique<TcpListener>(std::move(bind_host), port, std::move(allowed_peer), 1)),
      listener_(owned_.get()),
      single_client_(true) {}

TcpServerStream::TcpServerStream(TcpListener& shared) : listener_(&shared), single_client_(false) {}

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
  if (owned_) {
    owned_->shutdown();
  }
}

void TcpServerStream::refuse_extra_clients() {
  if (!listener_->pending() || peer_leaving(client_fd_)) {
    return;  // the newcomer waits until the departing client's last bytes are read
  }
  for (int i = 0; i < 16; ++i) {
    const int fd = listener_->accept_fd();
    if (fd < 0) {
      return;
    }
    ::close(fd);
    ++refused_;
    std::fprintf(
        stderr,
        "Connection attempt on port %u while maximum number of clients (1) is already connected\n",
        static_cast<unsigned>(listener_->port()));
  }
}

OpenStatus TcpServerStream::open_step() {
  const auto st = listener_->listen_step();
  if (st != OpenStatus::kConnected) {
    return st;
  }
  if (client_fd_ >= 0) {
    if (single_client_) {
      refuse_extra_clients();
    }
    return OpenStatus::kConnected;
  }
  const int fd = listener_->accept_fd();
  if (fd < 0) {
    return OpenStatus::kInProgress;
  }
  client_fd_ = fd;
  last_errno_ = 0;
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
