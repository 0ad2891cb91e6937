#pragma once
// A plain blocking-with-deadline TCP client for tests that play a controller's clients byte by
// byte (floods, idle connections, reconnects), independent of the driver's stepped clients.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace labmm::test {

class RawTcpClient {
 public:
  RawTcpClient() = default;
  RawTcpClient(const RawTcpClient&) = delete;
  RawTcpClient& operator=(const RawTcpClient&) = delete;
  RawTcpClient(RawTcpClient&& o) noexcept : fd_(o.fd_), closed_(o.closed_) { o.fd_ = -1; }
  RawTcpClient& operator=(RawTcpClient&& o) noexcept {
    if (this != &o) {
      close();
      fd_ = o.fd_;
      closed_ = o.closed_;
      o.fd_ = -1;
    }
    return *this;
  }
  ~RawTcpClient() { close(); }

  // source: the local address to connect from (loopback has all of 127.0.0.0/8).
  bool connect(std::uint16_t port, const char* host = "127.0.0.1", const char* source = nullptr) {
    close();
    closed_ = false;
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (source != nullptr) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      inet_pton(AF_INET, source, &local.sin_addr);
      if (::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
        close();
        return false;
      }
    }
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(port);
    inet_pton(AF_INET, host, &sa.sin_addr);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
      close();
      return false;
    }
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    return true;
  }
  void close() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
    fd_ = -1;
  }
  bool open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  bool send_all(std::string_view bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const auto n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) {
        return false;
      }
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
  // Sends what the socket takes now (a flood that must not block the test thread).
  std::size_t send_some(std::string_view bytes) {
    const auto n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  // Reads what arrives within timeout_ms (at most max bytes); empty on timeout; sets closed()
  // when the peer ended the connection.
  std::string recv_some(int timeout_ms, std::size_t max = 65536) {
    pollfd p{fd_, POLLIN, 0};
    if (fd_ < 0 || ::poll(&p, 1, timeout_ms) != 1) {
      return {};
    }
    std::string out(max, '\0');
    const auto n = ::recv(fd_, out.data(), out.size(), 0);
    if (n <= 0) {
      closed_ = true;
      return {};
    }
    out.resize(static_cast<std::size_t>(n));
    return out;
  }
  // Reads until `bytes` bytes arrived or the deadline passed.
  std::string recv_exact(std::size_t bytes, int timeout_ms) {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (out.size() < bytes && !closed_) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            end - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) {
        break;
      }
      out += recv_some(static_cast<int>(left), bytes - out.size());
    }
    return out;
  }
  // Reads up to and including the next '\n' (or until the deadline).
  std::string recv_line(int timeout_ms) {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!closed_ && (out.empty() || out.back() != '\n')) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            end - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) {
        break;
      }
      out += recv_some(static_cast<int>(left), 1);
    }
    return out;
  }
  bool closed() const { return closed_; }

 private:
  int fd_ = -1;
  bool closed_ = false;
};

}  // namespace labmm::test
