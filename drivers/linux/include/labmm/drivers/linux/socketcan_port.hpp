#pragma once
// SocketCAN CAN_RAW port: 29-bit (and 11-bit) frames, kernel receive filters, error frames
// through CAN_RAW_ERR_FILTER, never blocking.
//
// Failure policy (the wheel controller relies on it):
// - ENOBUFS (the interface's transmit queue is full): the frame is dropped and counted
//   (kDropped); we never wait for room, a late wheel set-point is worse than a missing one.
// - EAGAIN (the socket's send buffer is full): kWouldBlock, nothing sent.
// - ENETDOWN (the link went down, also reported on receive): kNetDown. While the link is down
//   every call returns kNetDown after a cheap SIOCGIFFLAGS check; once the interface is up again
//   the socket is reopened (bound afresh, filters set again, stale queue discarded) and counted.
#include <array>
#include <cstddef>
#include <cstdint>

#include "labmm/core/runtime/hal/can_port.hpp"

struct can_frame;  // <linux/can.h>; kept out of this header's includers

namespace labmm::drivers::linux {

// A receive filter: a frame passes when (frame_id & mask) == (id & mask). extended: match only
// 29-bit frames (CAN_EFF_FLAG is part of the match), otherwise only 11-bit frames.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = true;
};

inline constexpr std::size_t kMaxCanFilters = 8;

// CAN_ERR_* classes (values of <linux/can/error.h>, the kernel ABI) the base needs by name.
inline constexpr std::uint32_t kCanErrTxTimeout = 0x001;
inline constexpr std::uint32_t kCanErrController = 0x004;
inline constexpr std::uint32_t kCanErrBusOff = 0x040;
inline constexpr std::uint32_t kCanErrBusError = 0x080;
inline constexpr std::uint32_t kCanErrRestarted = 0x100;
inline constexpr std::uint32_t kCanErrAll = 0x1FFFFFFF;

struct CanPortOptions {
  std::array<char, 16> interface { 'c', 'a', 'n', '0' };  // IFNAMSIZ
  std::array<CanFilter, kMaxCanFilters> filters{};
  std::size_t filter_count = 0;  // 0: receive every data frame
  std::uint32_t error_mask =
      kCanErrTxTimeout | kCanErrController | kCanErrBusOff | kCanErrBusError | kCanErrRestarted;

  // Sets interface from a C string (truncated to 15 characters).
  void set_interface(const char* name);
  // Appends a filter; false when kMaxCanFilters are already set.
  bool add_filter(const CanFilter& filter);
};

struct CanPortStats {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t dropped_nobufs = 0;  // ENOBUFS: dropped, never blocked on
  std::uint64_t would_block = 0;
  std::uint64_t net_down = 0;  // calls answered kNetDown
  std::uint64_t reopens = 0;
  std::uint64_t filtered = 0;  // socketpair only: frames the emulated filter discarded
  std::uint64_t errors = 0;
};

// struct can_frame <-> labmm's CanFrame (flags out of the id, error class in id).
void to_linux_frame(const core::runtime::CanFrame& in, ::can_frame& out);
void from_linux_frame(const ::can_frame& in, core::runtime::CanFrame& out);
// The kernel's CAN_RAW filter semantics on a raw can_id (flags included); the socketpair port
// emulates the kernel with it, so both ports deliver the same frames.
bool passes_filters(const CanPortOptions& options, std::uint32_t raw_can_id);

class SocketCanPort final : public core::runtime::CanPort {
 public:
  explicit SocketCanPort(const CanPortOptions& options);
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  // socket(PF_CAN, SOCK_RAW, CAN_RAW), filters, error mask, bind. False on failure (errno in
  // last_errno(): EAFNOSUPPORT on a kernel without CAN, ENODEV for an unknown interface).
  bool open();
  void close();
  bool is_open() const { return fd_ >= 0; }

  core::runtime::CanStatus try_send(const core::runtime::CanFrame& frame) override;
  core::runtime::CanStatus try_receive(core::runtime::CanFrame& frame) override;
  // poll(): true when a frame or an error is waiting, false after timeout_ms (0: no wait).
  bool wait_readable(int timeout_ms);

  const CanPortStats& stats() const { return stats_; }
  int last_errno() const { return last_errno_; }
  int fd() const { return fd_; }

 private:
  // After ENETDOWN: true (and reopened) once the interface is up again.
  bool recover_link();
  core::runtime::CanStatus on_errno(int err);

  CanPortOptions options_;
  int fd_ = -1;
  bool link_down_ = false;
  int last_errno_ = 0;
  CanPortStats stats_;
};

}  // namespace labmm::drivers::linux
