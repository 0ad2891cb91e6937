#pragma once
// A listening TCP socket: bound to the configured interface address (a literal or a name
// resolved once at construction), non-blocking, SO_REUSEADDR. accept_fd() hands out one pending
// client at a time, already non-blocking with TCP_NODELAY and TCP_QUICKACK set; when an allowed
// peer address is configured, a client from any other address is closed at once and counted.
// TcpServerStream serves the accepted clients, one per stream.
#include <cstdint>
#include <string>

#include "labmm/core/runtime/hal/connectable_stream.hpp"

namespace labmm::drivers::linux {

class TcpListener {
 public:
  // allowed_peer: the only client address accepted (a literal or a name); empty: any.
  TcpListener(std::string bind_host, std::uint16_t port, std::string allowed_peer = {},
              int backlog = 16);
  ~TcpListener();
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;

  // Binds and listens (once). kConnected while listening, kUnreachable if a name did not
  // resolve, kError if bind/listen failed (errno in last_errno()).
  core::runtime::OpenStatus listen_step();
  // A newly accepted client from the allowed peer, or -1 if none is pending (never blocks).
  int accept_fd();
  // True if a client waits to be accepted.
  bool pending() const;
  void shutdown();

  bool resolved() const { return resolved_; }
  bool listening() const { return fd_ >= 0; }
  const std::string& host() const { return host_; }
  std::uint16_t port() const { return port_; }
  int last_errno() const { return last_errno_; }
  // Clients closed at accept because their address is not the allowed peer.
  std::uint64_t rejected_peers() const { return rejected_; }

 private:
  std::string host_;
  std::uint16_t port_;
  std::string allowed_text_;
  int backlog_;
  bool resolved_ = false;
  std::uint32_t addr_be_ = 0;
  bool restrict_peer_ = false;
  std::uint32_t allowed_be_ = 0;
  int fd_ = -1;
  int last_errno_ = 0;
  std::uint64_t rejected_ = 0;
};

// The IPv4 address of a literal or a name (getaddrinfo; may block), in network byte order.
bool resolve_ipv4(const std::string& host, std::uint32_t& addr_be);

}  // namespace labmm::drivers::linux
