// The in-memory CAN bus: frames cross in order in both directions, a full ring drops (and
// counts) instead of blocking, and a malformed frame is refused as the kernel refuses it.
#include <gtest/gtest.h>

#include "labmm/drivers/sim/world/memory_can_bus.hpp"

namespace {

using labmm::core::runtime::CanFrame;
using labmm::core::runtime::CanStatus;
using labmm::drivers::sim::world::MemoryCanBus;

CanFrame frame(std::uint32_t id, std::uint8_t b0) {
  CanFrame f;
  f.id = id;
  f.len = 1;
  f.extended = true;
  f.data[0] = b0;
  return f;
}

TEST(MemoryCanBus, FramesCrossInOrderBothWays) {
  MemoryCanBus bus(8);
  for (std::uint8_t i = 0; i < 5; ++i) {
    ASSERT_EQ(bus.host().try_send(frame(0x100U + i, i)), CanStatus::kOk);
  }
  ASSERT_EQ(bus.devices().try_send(frame(0x7, 42)), CanStatus::kOk);
  CanFrame f;
  EXPECT_EQ(bus.host().try_receive(f), CanStatus::kOk);  // the host gets only the devices' frame
  EXPECT_EQ(f.id, 0x7U);
  EXPECT_EQ(f.data[0], 42);
  EXPECT_EQ(bus.host().try_receive(f), CanStatus::kWouldBlock);
  for (std::uint8_t i = 0; i < 5; ++i) {
    ASSERT_EQ(bus.devices().try_receive(f), CanStatus::kOk);
    EXPECT_EQ(f.id, 0x100U + i);
    EXPECT_TRUE(f.extended);
    EXPECT_EQ(f.data[0], i);
  }
  EXPECT_EQ(bus.devices().try_receive(f), CanStatus::kWouldBlock);
}

TEST(MemoryCanBus, AFullRingDropsAndCountsAndWrapsAround) {
  MemoryCanBus bus(4);
  for (std::uint8_t i = 0; i < 4; ++i) {
    ASSERT_EQ(bus.host().try_send(frame(i, i)), CanStatus::kOk);
  }
  EXPECT_EQ(bus.host().try_send(frame(9, 9)), CanStatus::kDropped);
  EXPECT_EQ(bus.host().dropped(), 1U);
  EXPECT_EQ(bus.pending(1), 4U);
  CanFrame f;
  // Drain two, send two more: the ring wraps and order holds.
  ASSERT_EQ(bus.devices().try_receive(f), CanStatus::kOk);
  ASSERT_EQ(bus.devices().try_receive(f), CanStatus::kOk);
  ASSERT_EQ(bus.host().try_send(frame(4, 4)), CanStatus::kOk);
  ASSERT_EQ(bus.host().try_send(frame(5, 5)), CanStatus::kOk);
  for (std::uint32_t want = 2; want < 6; ++want) {
    ASSERT_EQ(bus.devices().try_receive(f), CanStatus::kOk);
    EXPECT_EQ(f.id, want);
  }
  EXPECT_EQ(bus.host().sent(), 6U);
}

TEST(MemoryCanBus, RefusesAFrameLongerThanEightBytes) {
  MemoryCanBus bus;
  CanFrame f = frame(1, 1);
  f.len = 9;
  EXPECT_EQ(bus.host().try_send(f), CanStatus::kError);
  EXPECT_EQ(bus.pending(1), 0U);
}

}  // namespace
