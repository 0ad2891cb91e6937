#pragma once
// An in-memory CAN bus with two ends: the simulation's stand-in for a socketpair carrying
// struct can_frame, without OS headers (drivers/linux owns those). A frame sent on one end is
// received on the other, in order. Each direction is a fixed ring sized at construction (the
// kernel's txqueuelen plus the socket buffer): a full ring refuses the frame with kDropped, as
// ENOBUFS does, and counts it. Single-threaded (the simulation's one thread steps both ends);
// nothing allocates after construction.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "labmm/core/runtime/hal/can_port.hpp"

namespace labmm::drivers::sim::world {

class MemoryCanBus {
 public:
  class End final : public core::runtime::CanPort {
   public:
    core::runtime::CanStatus try_send(const core::runtime::CanFrame& frame) override;
    core::runtime::CanStatus try_receive(core::runtime::CanFrame& frame) override;
    // Frames this end could not send because the peer's ring was full.
    std::uint64_t dropped() const { return dropped_; }
    std::uint64_t sent() const { return sent_; }

   private:
    friend class MemoryCanBus;
    End(MemoryCanBus& bus, int side) : bus_(bus), side_(side) {}
    MemoryCanBus& bus_;
    int side_;
    std::uint64_t dropped_ = 0;
    std::uint64_t sent_ = 0;
  };

  explicit MemoryCanBus(std::size_t frames_per_direction = 1024);
  MemoryCanBus(const MemoryCanBus&) = delete;
  MemoryCanBus& operator=(const MemoryCanBus&) = delete;

  End& host() { return host_; }        // the controller's end (BaseController)
  End& devices() { return devices_; }  // the drives' end (SimPumaBus)
  // Frames waiting to be received by the host (0) or the devices (1).
  std::size_t pending(int side) const { return rings_[static_cast<std::size_t>(side)].size; }

 private:
  struct FrameRing {
    std::vector<core::runtime::CanFrame> buf;
    std::size_t head = 0;
    std::size_t size = 0;
  };
  // rings_[s] holds the frames side s will receive.
  FrameRing rings_[2];
  End host_;
  End devices_;
};

}  // namespace labmm::drivers::sim::world
