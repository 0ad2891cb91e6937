// The socketpair CAN port (the simulation's bus) and the parts of the SocketCAN port that run
// without a CAN-capable kernel: frame conversion, the kernel's filter rules, failure reporting.
// The SocketCAN path on a real kernel stack is the can-qemu test's.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include <cerrno>

#include "labmm/drivers/linux/socketcan_port.hpp"
#include "labmm/drivers/linux/socketpair_can_port.hpp"

namespace {

namespace lx = labmm::drivers::linux;
using labmm::core::runtime::CanFrame;
using labmm::core::runtime::CanStatus;

CanFrame ext(std::uint32_t id, std::uint8_t len = 2) {
  CanFrame f;
  f.id = id;
  f.extended = true;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  return f;
}

TEST(CanFrameConversion, RoundTripsFlagsAndPayload) {
  ::can_frame k;
  CanFrame f = ext(0x02020483, 4);
  lx::to_linux_frame(f, k);
  EXPECT_EQ(k.can_id, 0x02020483u | CAN_EFF_FLAG);
  EXPECT_EQ(k.can_dlc, 4);
  CanFrame back;
  lx::from_linux_frame(k, back);
  EXPECT_EQ(back.id, f.id);
  EXPECT_TRUE(back.extended);
  EXPECT_EQ(back.len, 4);
  EXPECT_EQ(back.data, f.data);
  CanFrame s;
  s.id = 0x7FF;
  s.remote = true;
  lx::to_linux_frame(s, k);
  EXPECT_EQ(k.can_id, 0x7FFu | CAN_RTR_FLAG);
  CanFrame e;
  e.error = true;
  e.id = lx::kCanErrBusOff;
  e.len = 8;
  lx::to_linux_frame(e, k);
  EXPECT_EQ(k.can_id, CAN_ERR_FLAG | CAN_ERR_BUSOFF);
  lx::from_linux_frame(k, back);
  EXPECT_TRUE(back.error);
  EXPECT_FALSE(back.extended);
  EXPECT_EQ(back.id, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  // The ABI constants we name match the kernel's.
  EXPECT_EQ(lx::kCanErrRestarted, static_cast<std::uint32_t>(CAN_ERR_RESTARTED));
  EXPECT_EQ(lx::kCanErrController, static_cast<std::uint32_t>(CAN_ERR_CRTL));
  EXPECT_EQ(lx::kCanErrTxTimeout, static_cast<std::uint32_t>(CAN_ERR_TX_TIMEOUT));
  EXPECT_EQ(lx::kCanErrBusError, static_cast<std::uint32_t>(CAN_ERR_BUSERROR));
}

TEST(CanFilters, KernelRules) {
  lx::CanPortOptions o;
  EXPECT_TRUE(lx::passes_filters(o, 0x123));  // no filter: everything
  ASSERT_TRUE(o.add_filter({0x02020000, 0x1FFF0000, true}));
  EXPECT_TRUE(lx::passes_filters(o, 0x02020483u | CAN_EFF_FLAG));
  EXPECT_FALSE(lx::passes_filters(o, 0x03020483u | CAN_EFF_FLAG));    // other device type
  EXPECT_FALSE(lx::passes_filters(o, 0x483u));                        // 11-bit never matches
  EXPECT_TRUE(lx::passes_filters(o, CAN_ERR_FLAG | CAN_ERR_BUSOFF));  // error mask, not filters
  o.error_mask = lx::kCanErrController;
  EXPECT_FALSE(lx::passes_filters(o, CAN_ERR_FLAG | CAN_ERR_BUSOFF));
  for (int i = 1; i < 8; ++i) ASSERT_TRUE(o.add_filter({0x100, 0x7FF, false}));
  EXPECT_FALSE(o.add_filter({0x100, 0x7FF, false}));
  EXPECT_TRUE(lx::passes_filters(o, 0x100));
  EXPECT_FALSE(lx::passes_filters(o, 0x100u | CAN_EFF_FLAG));  // standard filter: 11-bit only
  o.set_interface("a-very-long-interface-name");
  EXPECT_EQ(o.interface[15], '\0');
}

TEST(SocketpairCanPort, CarriesFramesBothWays) {
  lx::SocketpairCanPort a, b;
  ASSERT_TRUE(lx::SocketpairCanPort::connect(a, b));
  CanFrame got;
  EXPECT_EQ(b.try_receive(got), CanStatus::kWouldBlock);
  EXPECT_FALSE(b.wait_readable(0));
  for (std::uint32_t i = 0; i < 100; ++i) ASSERT_EQ(a.try_send(ext(0x1000 + i)), CanStatus::kOk);
  EXPECT_TRUE(b.wait_readable(0));
  for (std::uint32_t i = 0; i < 100; ++i) {
    ASSERT_EQ(b.try_receive(got), CanStatus::kOk);
    ASSERT_EQ(got.id, 0x1000 + i);  // in order
    ASSERT_EQ(got.data[1], 0xA1);
  }
  EXPECT_EQ(b.try_receive(got), CanStatus::kWouldBlock);
  ASSERT_EQ(b.try_send(ext(0x42)), CanStatus::kOk);
  ASSERT_EQ(a.try_receive(got), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x42u);
  EXPECT_EQ(a.stats().sent, 100u);
  EXPECT_EQ(b.stats().received, 100u);
}

TEST(SocketpairCanPort, EmulatesFiltersAndErrorMask) {
  lx::SocketpairCanPort a, b;
  ASSERT_TRUE(lx::SocketpairCanPort::connect(a, b));
  lx::CanPortOptions o;
  o.add_filter({0x02020000, 0x1FFF0000, true});
  o.error_mask = lx::kCanErrBusOff;
  b.set_options(o);
  CanFrame std_frame;
  std_frame.id = 0x123;
  std_frame.len = 1;
  CanFrame restarted;
  restarted.error = true;
  restarted.id = lx::kCanErrRestarted;
  CanFrame busoff = restarted;
  busoff.id = lx::kCanErrBusOff;
  ASSERT_EQ(a.try_send(std_frame), CanStatus::kOk);
  ASSERT_EQ(a.try_send(ext(0x05020000)), CanStatus::kOk);
  ASSERT_EQ(a.try_send(restarted), CanStatus::kOk);  // masked out
  ASSERT_EQ(a.try_send(ext(0x02021545)), CanStatus::kOk);
  ASSERT_EQ(a.try_send(busoff), CanStatus::kOk);
  CanFrame got;
  ASSERT_EQ(b.try_receive(got), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x02021545u);
  ASSERT_EQ(b.try_receive(got), CanStatus::kOk);
  EXPECT_TRUE(got.error);
  EXPECT_EQ(got.id, lx::kCanErrBusOff);
  EXPECT_EQ(b.try_receive(got), CanStatus::kWouldBlock);
  EXPECT_EQ(b.stats().filtered, 3u);
  EXPECT_EQ(b.stats().error_frames, 1u);
}

TEST(SocketpairCanPort, LinkDownAndReopen) {
  lx::SocketpairCanPort a, b;
  ASSERT_TRUE(lx::SocketpairCanPort::connect(a, b));
  a.set_link_up(false);
  EXPECT_EQ(a.try_send(ext(1)), CanStatus::kNetDown);
  CanFrame got;
  EXPECT_EQ(a.try_receive(got), CanStatus::kNetDown);
  ASSERT_EQ(b.try_send(ext(2)), CanStatus::kOk);  // lost: a's socket is gone meanwhile
  a.set_link_up(true);
  EXPECT_EQ(a.stats().reopens, 1u);
  EXPECT_EQ(a.try_receive(got), CanStatus::kWouldBlock);
  ASSERT_EQ(b.try_send(ext(3)), CanStatus::kOk);
  ASSERT_EQ(a.try_receive(got), CanStatus::kOk);
  EXPECT_EQ(got.id, 3u);
  EXPECT_EQ(a.stats().net_down, 2u);
}

TEST(SocketpairCanPort, FullQueueNeverBlocks) {
  lx::SocketpairCanPort a, b;
  ASSERT_TRUE(lx::SocketpairCanPort::connect(a, b));
  int refused = 0;
  for (int i = 0; i < 100000 && refused == 0; ++i) {
    if (a.try_send(ext(static_cast<std::uint32_t>(i))) != CanStatus::kOk) ++refused;
  }
  EXPECT_EQ(refused, 1);  // the loop ended because the queue filled, not by blocking
  EXPECT_EQ(a.stats().would_block + a.stats().dropped_nobufs, 1u);
}

TEST(SocketCanPort, ReportsMissingKernelSupportOrInterface) {
  lx::CanPortOptions o;
  o.set_interface("labmmnone0");
  lx::SocketCanPort port(o);
  EXPECT_FALSE(port.open());  // EAFNOSUPPORT here, ENODEV on a kernel with CAN
  EXPECT_TRUE(port.last_errno() == EAFNOSUPPORT || port.last_errno() == ENODEV ||
              port.last_errno() == EPROTONOSUPPORT)
      << port.last_errno();
  EXPECT_FALSE(port.is_open());
  // A port that cannot open answers kNetDown (it keeps trying), never blocks or crashes.
  CanFrame f;
  EXPECT_EQ(port.try_receive(f), CanStatus::kNetDown);
  EXPECT_EQ(port.try_send(ext(1)), CanStatus::kNetDown);
}

}  // namespace
