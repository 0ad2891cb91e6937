#pragma once
// A TCP client to one configured peer, as a non-blocking ConnectableStream: open_step() starts a
// non-blocking connect() and polls it; TCP_NODELAY and TCP_QUICKACK are set (QUICKACK again
// after each read, since Linux clears it). The address is resolved once, at construction.
#include <cstdint>
#include <string>

#include "labmm/core/runtime/hal/connectable_stream.hpp"

namespace labmm::drivers::linux {

class TcpClientStream final : public core::runtime::ConnectableStream {
 public:
  TcpClientStream(std::string host, std::uint16_t port);
  ~TcpClientStream() override;
  TcpClientStream(const TcpClientStream&) = delete;
  TcpClientStream& operator=(const TcpClientStream&) = delete;

  core::runtime::OpenStatus open_step() override;
  core::runtime::IoResult read_some(std::span<std::byte> out) override;
  core::runtime::IoResult write_some(std::span<const std::byte> in) override;
  bool is_open() const override { return connected_; }
  void close() override;

  const std::string& host() const { return host_; }
  std::uint16_t port() const { return port_; }
  // errno of the last failed connect (ECONNREFUSED, EHOSTUNREACH, ...), 0 if none.
  int last_errno() const { return last_errno_; }
  // The socket, for a caller that waits for data with poll() (-1 when closed).
  int fd() const { return fd_; }

 private:
  std::string host_;
  std::uint16_t port_;
  bool resolved_ = false;
  std::uint32_t addr_be_ = 0;
  int fd_ = -1;
  bool connecting_ = false;
  bool connected_ = false;
  int last_errno_ = 0;
};

}  // namespace labmm::drivers::linux
