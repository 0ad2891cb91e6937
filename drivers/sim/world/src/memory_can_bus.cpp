#include "labmm/drivers/sim/world/memory_can_bus.hpp"

namespace labmm::drivers::sim::world {

using core::runtime::CanFrame;
using core::runtime::CanStatus;

MemoryCanBus::MemoryCanBus(std::size_t frames_per_direction) : host_(*this, 0), devices_(*this, 1) {
  const std::size_t n = frames_per_direction > 0 ? frames_per_direction : 1;
  rings_[0].buf.resize(n);
  rings_[1].buf.resize(n);
}

CanStatus MemoryCanBus::End::try_send(const CanFrame& frame) {
  if (frame.len > 8) {
    return CanStatus::kError;  // as the kernel refuses a can_frame with can_dlc > 8 (EINVAL)
  }
  FrameRing& ring = bus_.rings_[1 - side_];
  if (ring.size == ring.buf.size()) {
    ++dropped_;
    return CanStatus::kDropped;
  }
  ring.buf[(ring.head + ring.size) % ring.buf.size()] = frame;
  ++ring.size;
  ++sent_;
  return CanStatus::kOk;
}

CanStatus MemoryCanBus::End::try_receive(CanFrame& frame) {
  FrameRing& ring = bus_.rings_[side_];
  if (ring.size == 0) {
    return CanStatus::kWouldBlock;
  }
  frame = ring.buf[ring.head];
  ring.head = (ring.head + 1) % ring.buf.size();
  --ring.size;
  return CanStatus::kOk;
}

}  // namespace labmm::drivers::sim::world
