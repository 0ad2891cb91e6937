#pragma once
// An in-process CAN bus: socketpair(AF_UNIX, SOCK_SEQPACKET) carrying one struct can_frame per
// datagram, so the simulation and the tests use the same read/write/poll path as SocketCAN.
// Receive filters and the error mask are emulated with the kernel's CAN_RAW rules
// (passes_filters), error frames are frames with CAN_ERR_FLAG. A link-down switch stands in
// for ENETDOWN. One bus connects exactly two ends (the host and the simulated drives); each
// end's frames are seen only by the other, as SocketCAN does without CAN_RAW_RECV_OWN_MSGS.
#include "labmm/core/runtime/hal/can_port.hpp"
#include "labmm/drivers/linux/socketcan_port.hpp"

namespace labmm::drivers::linux {

class SocketpairCanPort final : public core::runtime::CanPort {
 public:
  SocketpairCanPort() = default;
  ~SocketpairCanPort() override;
  SocketpairCanPort(const SocketpairCanPort&) = delete;
  SocketpairCanPort& operator=(const SocketpairCanPort&) = delete;

  // Connects a and b (closing what they held). False when socketpair() fails.
  static bool connect(SocketpairCanPort& a, SocketpairCanPort& b);

  // Filters and error mask of this end's receive side (interface is ignored).
  void set_options(const CanPortOptions& options) { options_ = options; }
  // Fault injection: while down, try_send/try_receive return kNetDown; bringing it back up
  // counts a reopen and discards what was queued meanwhile (a reopened socket starts empty).
  void set_link_up(bool up);
  bool link_up() const { return link_up_; }

  core::runtime::CanStatus try_send(const core::runtime::CanFrame& frame) override;
  core::runtime::CanStatus try_receive(core::runtime::CanFrame& frame) override;
  bool wait_readable(int timeout_ms);

  void close();
  bool is_open() const { return fd_ >= 0; }
  const CanPortStats& stats() const { return stats_; }

 private:
  CanPortOptions options_;
  int fd_ = -1;
  bool link_up_ = true;
  CanPortStats stats_;
};

}  // namespace labmm::drivers::linux
