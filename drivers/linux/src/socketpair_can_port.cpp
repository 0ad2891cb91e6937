#include "labmm/drivers/linux/socketpair_can_port.hpp"

#include <linux/can.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

namespace labmm::drivers::linux {

using core::runtime::CanFrame;
using core::runtime::CanStatus;

SocketpairCanPort::~SocketpairCanPort() {
  close();
}

bool SocketpairCanPort::connect(SocketpairCanPort& a, SocketpairCanPort& b) {
  a.close();
  b.close();
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, fds) != 0) {
    return false;
  }
  a.fd_ = fds[0];
  b.fd_ = fds[1];
  return true;
}

void SocketpairCanPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SocketpairCanPort::set_link_up(bool up) {
  if (up && !link_up_ && fd_ >= 0) {
    // A reopened socket starts empty: discard what queued while the link was down.
    ::can_frame stale;
    while (::recv(fd_, &stale, sizeof(stale), MSG_DONTWAIT) > 0) {
    }
    ++stats_.reopens;
  }
  link_up_ = up;
}

CanStatus SocketpairCanPort::try_send(const CanFrame& frame) {
  if (fd_ < 0) {
    ++stats_.errors;
    return CanStatus::kError;
  }
  if (!link_up_) {
    ++stats_.net_down;
    return CanStatus::kNetDown;
  }
  ::can_frame out;
  to_linux_frame(frame, out);
  const ssize_t n = ::send(fd_, &out, sizeof(out), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(sizeof(out))) {
    ++stats_.sent;
    return CanStatus::kOk;
  }
  if (n < 0 && errno == EAGAIN) {
    ++stats_.would_block;
    return CanStatus::kWouldBlock;
  }
  if (n < 0 && errno == ENOBUFS) {
    ++stats_.dropped_nobufs;
    return CanStatus::kDropped;
  }
  ++stats_.errors;
  return CanStatus::kError;
}

CanStatus SocketpairCanPort::try_receive(CanFrame& frame) {
  if (fd_ < 0) {
    ++stats_.errors;
    return CanStatus::kError;
  }
  if (!link_up_) {
    ++stats_.net_down;
    return CanStatus::kNetDown;
  }
  for (;;) {
    ::can_frame in;
    const ssize_t n = ::recv(fd_, &in, sizeof(in), MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN) return CanStatus::kWouldBlock;
      ++stats_.errors;
      return CanStatus::kError;
    }
    if (n == 0) {  // the other end closed
      ++stats_.errors;
      return CanStatus::kError;
    }
    if (n != static_cast<ssize_t>(sizeof(in))) {
      ++stats_.errors;
      return CanStatus::kError;
    }
    if (!passes_filters(options_, in.can_id)) {
      ++stats_.filtered;
      continue;
    }
    from_linux_frame(in, frame);
    if (frame.error) {
      ++stats_.error_frames;
    } else {
      ++stats_.received;
    }
    return CanStatus::kOk;
  }
}

bool SocketpairCanPort::wait_readable(int timeout_ms) {
  if (fd_ < 0) return false;
  ::pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

}  // namespace labmm::drivers::linux
