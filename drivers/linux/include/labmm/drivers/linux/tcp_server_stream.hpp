#pragma once
// A TCP server connection as a non-blocking ConnectableStream, in one of two forms:
// - a server for exactly one client, with its own TcpListener (backlog 1) bound to the
//   configured interface address: a second client is accepted and closed ("maximum number of
//   clients (1) is already connected"), as the UR driver's PC-side servers do, but only while
//   the first is still there: a client whose peer has shut down is let go first, so a client
//   that reconnects at once gets in;
// - one slot of a shared TcpListener (a port serving several clients): open_step() takes the
//   next pending client when the slot is free; clients beyond the slots wait in the backlog.
// Either way, only the listener's allowed peer address gets in when one is configured.
#include <cstdint>
#include <memory>
#include <string>

#include "labmm/core/runtime/hal/connectable_stream.hpp"
#include "labmm/drivers/linux/tcp_listener.hpp"

namespace labmm::drivers::linux {

class TcpServerStream final : public core::runtime::ConnectableStream {
 public:
  TcpServerStream(std::string bind_host, std::uint16_t port, std::string allowed_peer = {});
  explicit TcpServerStream(TcpListener& shared);
  ~TcpServerStream() override;
  TcpServerStream(const TcpServerStream&) = delete;
  TcpServerStream& operator=(const TcpServerStream&) = delete;

  // Listens (once), accepts a pending client; kConnected while one is connected.
  core::runtime::OpenStatus open_step() override;
  core::runtime::IoResult read_some(std::span<std::byte> out) override;
  core::runtime::IoResult write_some(std::span<const std::byte> in) override;
  bool is_open() const override { return client_fd_ >= 0; }
  // Closes the client connection; the server keeps listening.
  void close() override;
  // Stops listening too (the port is free afterwards); a slot only drops its client.
  void shutdown();

  std::uint16_t port() const { return listener_->port(); }
  const TcpListener& listener() const { return *listener_; }
  std::uint64_t refused_clients() const { return refused_; }
  int last_errno() const { return last_errno_ != 0 ? last_errno_ : listener_->last_errno(); }
  // The client's socket (-1 when none), for a caller that waits with poll().
  int fd() const { return client_fd_; }

 private:
  void refuse_extra_clients();
  std::unique_ptr<TcpListener> owned_;
  TcpListener* listener_;
  bool single_client_;
  int client_fd_ = -1;
  std::uint64_t refused_ = 0;
  int last_errno_ = 0;
};

}  // namespace labmm::drivers::linux
