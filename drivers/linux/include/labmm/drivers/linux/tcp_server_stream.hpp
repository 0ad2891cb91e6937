#pragma once
// A TCP server for exactly one client, as a non-blocking ConnectableStream: bound to the
// configured interface address only, SO_REUSEADDR, listen backlog 1, TCP_NODELAY on the
// accepted socket. A second client is accepted and closed at once ("maximum number of clients
// (1) is already connected"), as the UR driver's servers do.
#include <cstdint>
#include <string>

#include "labmm/core/runtime/hal/connectable_stream.hpp"

namespace labmm::drivers::linux {

class TcpServerStream final : public core::runtime::ConnectableStream {
 public:
  TcpServerStream(std::string bind_host, std::uint16_t port);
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
  // Stops listening too (the port is free afterwards).
  void shutdown();

  std::uint16_t port() const { return port_; }
  std::uint64_t refused_clients() const { return refused_; }
  int last_errno() const { return last_errno_; }

 private:
  void refuse_extra_clients();
  std::string host_;
  std::uint16_t port_;
  int listen_fd_ = -1;
  int client_fd_ = -1;
  std::uint64_t refused_ = 0;
  int last_errno_ = 0;
};

}  // namespace labmm::drivers::linux
