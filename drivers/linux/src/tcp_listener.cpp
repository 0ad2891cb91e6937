#include "labmm/drivers/linux/tcp_listener.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

namespace labmm::drivers::linux {

using core::runtime::OpenStatus;

bool resolve_ipv4(const std::string& host, std::uint32_t& addr_be) {
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) == 1) {
    addr_be = a.s_addr;
    return true;
  }
  // "localhost" is the loopback address whatever /etc/hosts says (RFC 6761 6.3: a minimal
  // system may have no hosts file, and the name must not go to DNS).
  if (host == "localhost") {
    addr_be = htonl(INADDR_LOOPBACK);
    return true;
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (host.empty() || getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || res == nullptr) {
    return false;
  }
  addr_be = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr.s_addr;
  freeaddrinfo(res);
  return true;
}

TcpListener::TcpListener(std::string bind_host, std::uint16_t port, std::string allowed_peer,
                         int backlog)
    : host_(std::move(bind_host)),
      port_(port),
      allowed_text_(std::move(allowed_peer)),
      backlog_(backlog) {
  // Names are resolved here, once (it may block), never on the cyclic path.
  resolved_ = resolve_ipv4(host_, addr_be_);
  if (!allowed_text_.empty()) {
    restrict_peer_ = true;
    resolved_ = resolve_ipv4(allowed_text_, allowed_be_) && resolved_;
  }
}

TcpListener::~TcpListener() {
  shutdown();
}

void TcpListener::shutdown() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
  fd_ = -1;
}

OpenStatus TcpListener::listen_step() {
  if (fd_ >= 0) {
    return OpenStatus::kConnected;
  }
  if (!resolved_) {
    return OpenStatus::kUnreachable;
  }
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(port_);
  sa.sin_addr.s_addr = addr_be_;
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    last_errno_ = errno;
    return OpenStatus::kError;
  }
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0 ||
      ::listen(fd_, backlog_) != 0) {
    last_errno_ = errno;
    ::close(fd_);
    fd_ = -1;
    return OpenStatus::kError;
  }
  return OpenStatus::kConnected;
}

bool TcpListener::pending() const {
  if (fd_ < 0) {
    return false;
  }
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, 0) == 1 && (p.revents & POLLIN) != 0;
}

int TcpListener::accept_fd() {
  if (listen_step() != OpenStatus::kConnected) {
    return -1;
  }
  // Bounded: a burst of clients from other addresses cannot hold the caller's cycle.
  for (int i = 0; i < 16; ++i) {
    sockaddr_in peer{};
    socklen_t len = sizeof peer;
    const int fd =
        ::accept4(fd_, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      return -1;
    }
    if (restrict_peer_ && peer.sin_addr.s_addr != allowed_be_) {
      ::close(fd);
      ++rejected_;
      char text[INET_ADDRSTRLEN] = {};
      inet_ntop(AF_INET, &peer.sin_addr, text, sizeof text);
      std::fprintf(stderr, "Connection from %s on port %u refused: only %s is accepted\n", text,
                   static_cast<unsigned>(port_), allowed_text_.c_str());
      continue;
    }
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::setsockopt(fd, IPPROTO_TCP, TCP_QUICKACK, &one, sizeof one);
    return fd;
  }
  return -1;
}

}  // namespace labmm::drivers::linux
