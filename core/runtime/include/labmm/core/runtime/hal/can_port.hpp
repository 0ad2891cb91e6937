#pragma once
// A CAN port: SocketCAN CAN_RAW on the robot (drivers/linux), a socketpair carrying frames in
// simulation and tests. The frame type is ours (core/ does not include OS headers); the linux
// port converts to struct can_frame.
#include <array>
#include <cstdint>

namespace labmm::core::runtime {

struct CanFrame {
  std::uint32_t id = 0;  // 29-bit when extended, 11-bit otherwise (flags below, not in id)
  std::uint8_t len = 0;  // 0..8
  bool extended = false;
  bool remote = false;
  bool error = false;  // an error frame: id holds the CAN_ERR_* class bits
  std::array<std::uint8_t, 8> data{};
};

enum class CanStatus : std::uint8_t {
  kOk,
  kWouldBlock,  // nothing received / transmit queue full right now
  kDropped,     // ENOBUFS: the frame was dropped and counted, never blocked on
  kNetDown,     // ENETDOWN: the interface is down; the port must be reopened
  kError,
};

class CanPort {
 public:
  virtual ~CanPort() = default;
  virtual CanStatus try_send(const CanFrame& frame) = 0;
  virtual CanStatus try_receive(CanFrame& frame) = 0;
};

}  // namespace labmm::core::runtime
