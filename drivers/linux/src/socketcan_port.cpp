#include "labmm/drivers/linux/socketcan_port.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace labmm::drivers::linux {

using core::runtime::CanFrame;
using core::runtime::CanStatus;

void CanPortOptions::set_interface(const char* name) {
  interface.fill('\0');
  for (std::size_t i = 0; i + 1 < interface.size() && name[i] != '\0'; ++i) interface[i] = name[i];
}

bool CanPortOptions::add_filter(const CanFilter& filter) {
  if (filter_count >= filters.size()) return false;
  filters[filter_count++] = filter;
  return true;
}

void to_linux_frame(const CanFrame& in, ::can_frame& out) {
  std::memset(&out, 0, sizeof(out));
  if (in.error) {
    out.can_id = (in.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else if (in.extended) {
    out.can_id = (in.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    out.can_id = in.id & CAN_SFF_MASK;
  }
  if (in.remote) out.can_id |= CAN_RTR_FLAG;
  out.can_dlc = in.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : in.len;
  std::memcpy(out.data, in.data.data(), out.can_dlc);
}

void from_linux_frame(const ::can_frame& in, CanFrame& out) {
  out.error = (in.can_id & CAN_ERR_FLAG) != 0;
  out.extended = !out.error && (in.can_id & CAN_EFF_FLAG) != 0;
  out.remote = (in.can_id & CAN_RTR_FLAG) != 0;
  if (out.error) {
    out.id = in.can_id & CAN_ERR_MASK;
  } else {
    out.id = in.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  }
  out.len = in.can_dlc > CAN_MAX_DLEN ? CAN_MAX_DLEN : in.can_dlc;
  out.data.fill(0);
  std::memcpy(out.data.data(), in.data, out.len);
}

namespace {

::can_filter to_kernel_filter(const CanFilter& f) {
  ::can_filter k{};
  if (f.extended) {
    k.can_id = (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
    k.can_mask = (f.mask & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    k.can_id = f.id & CAN_SFF_MASK;
    k.can_mask = (f.mask & CAN_SFF_MASK) | CAN_EFF_FLAG;
  }
  return k;
}

}  // namespace

bool passes_filters(const CanPortOptions& options, std::uint32_t raw_can_id) {
  if ((raw_can_id & CAN_ERR_FLAG) != 0)
    return (raw_can_id & options.error_mask & CAN_ERR_MASK) != 0;
  if (options.filter_count == 0) return true;
  for (std::size_t i = 0; i < options.filter_count; ++i) {
    const ::can_filter k = to_kernel_filter(options.filters[i]);
    if ((raw_can_id & k.can_mask) == (k.can_id & k.can_mask)) return true;
  }
  return false;
}

SocketCanPort::SocketCanPort(const CanPortOptions& options) : options_(options) {}

SocketCanPort::~SocketCanPort() {
  close();
}

bool SocketCanPort::open() {
  close();
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    last_errno_ = errno;
    return false;
  }
  bool ok = true;
  if (options_.filter_count > 0) {
    ::can_filter filters[kMaxCanFilters];
    for (std::size_t i = 0; i < options_.filter_count; ++i) {
      filters[i] = to_kernel_filter(options_.filters[i]);
    }
    ok = ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                      static_cast<socklen_t>(options_.filter_count * sizeof(::can_filter))) == 0;
  }
  const can_err_mask_t err_mask = options_.error_mask & CAN_ERR_MASK;
  ok = ok && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) == 0;
  ::sockaddr_can addr{};
  addr.can_family = AF_CAN;
  if (ok) {
    addr.can_ifindex = static_cast<int>(::if_nametoindex(options_.interface.data()));
    ok = addr.can_ifindex != 0;
  }
  ok = ok && ::bind(fd, reinterpret_cast<const ::sockaddr*>(&addr), sizeof(addr)) == 0;
  if (!ok) {
    last_errno_ = errno;
    ::close(fd);
    return false;
  }
  fd_ = fd;
  link_down_ = false;
  return true;
}

void SocketCanPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

CanStatus SocketCanPort::on_errno(int err) {
  last_errno_ = err;
  switch (err) {
    case EAGAIN:
      ++stats_.would_block;
      return CanStatus::kWouldBlock;
    case ENOBUFS:
      ++stats_.dropped_nobufs;
      return CanStatus::kDropped;
    case ENETDOWN:
      link_down_ = true;
      ++stats_.net_down;
      return CanStatus::kNetDown;
    default:
      ++stats_.errors;
      return CanStatus::kError;
  }
}

bool SocketCanPort::recover_link() {
  if (!link_down_ && fd_ >= 0) return true;
  // SIOCGIFFLAGS needs any socket; the CAN one we hold is enough. Without one (the interface
  // vanished, open failed) try to open again, which fails cheaply while it is absent.
  if (fd_ >= 0) {
    ::ifreq ifr{};
    std::memcpy(ifr.ifr_name, options_.interface.data(), IFNAMSIZ);
    if (::ioctl(fd_, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) == 0) return false;
  }
  const bool was_down = link_down_;
  if (!open()) return false;
  if (was_down) ++stats_.reopens;
  return true;
}

CanStatus SocketCanPort::try_send(const CanFrame& frame) {
  if (!recover_link()) {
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
  if (n >= 0) {
    ++stats_.errors;
    return CanStatus::kError;
  }
  return on_errno(errno);
}

CanStatus SocketCanPort::try_receive(CanFrame& frame) {
  if (!recover_link()) {
    ++stats_.net_down;
    return CanStatus::kNetDown;
  }
  ::can_frame in;
  const ssize_t n = ::recv(fd_, &in, sizeof(in), MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof(in))) {
    from_linux_frame(in, frame);
    if (frame.error) {
      ++stats_.error_frames;
    } else {
      ++stats_.received;
    }
    return CanStatus::kOk;
  }
  if (n >= 0) {  // a CAN FD frame cannot arrive: CAN_RAW_FD_FRAMES is off
    ++stats_.errors;
    return CanStatus::kError;
  }
  return on_errno(errno);
}

bool SocketCanPort::wait_readable(int timeout_ms) {
  if (fd_ < 0) return false;
  ::pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

}  // namespace labmm::drivers::linux
