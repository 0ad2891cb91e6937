// Runs inside the QEMU guest (toolchain/qemu/run_can_qemu.sh) on a real kernel CAN stack:
// labmm's SocketCAN port, the Puma codec and the base controller against simulated drives over
// vcan0. Commands and feedback, kernel receive filters, CAN_RAW_ERR_FILTER, an injected bus-off
// error frame, the link taken down (ENETDOWN) and brought back (reopen).
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "labmm/drivers/can_wheels/base_controller.hpp"
#include "labmm/drivers/can_wheels/fixed_point.hpp"
#include "labmm/drivers/can_wheels/puma_codec.hpp"
#include "labmm/drivers/linux/socketcan_port.hpp"
#include "labmm/drivers/sim/puma/sim_puma_bus.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace cw = labmm::drivers::can_wheels;
namespace lx = labmm::drivers::linux;
using labmm::core::runtime::BaseMode;
using labmm::core::runtime::CanFrame;
using labmm::core::runtime::CanStatus;

constexpr const char* kInterface = "vcan0";

lx::CanPortOptions host_options() {
  lx::CanPortOptions o;
  o.set_interface(kInterface);
  o.add_filter({cw::kPumaFilterId, cw::kPumaFilterMask, true});
  return o;
}

lx::CanPortOptions open_options(std::uint32_t error_mask) {
  lx::CanPortOptions o;
  o.set_interface(kInterface);
  o.error_mask = error_mask;
  return o;
}

bool set_link(bool up) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  ::ifreq ifr{};
  std::strncpy(ifr.ifr_name, kInterface, IFNAMSIZ - 1);
  bool ok = ::ioctl(fd, SIOCGIFFLAGS, &ifr) == 0;
  if (ok) {
    if (up) {
      ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP);
    } else {
      ifr.ifr_flags = static_cast<short>(ifr.ifr_flags & ~IFF_UP);
    }
    ok = ::ioctl(fd, SIOCSIFFLAGS, &ifr) == 0;
  }
  ::close(fd);
  return ok;
}

// Receives with poll() up to timeout_ms; kWouldBlock when nothing came.
CanStatus receive(lx::SocketCanPort& port, CanFrame& f, int timeout_ms) {
  const CanStatus s = port.try_receive(f);
  if (s != CanStatus::kWouldBlock) return s;
  if (!port.wait_readable(timeout_ms)) return CanStatus::kWouldBlock;
  return port.try_receive(f);
}

TEST(SocketCanOnVcan, RoundTripsInOrder) {
  lx::SocketCanPort host(host_options());
  lx::SocketCanPort drives(open_options(0));
  ASSERT_TRUE(host.open()) << std::strerror(host.last_errno());
  ASSERT_TRUE(drives.open()) << std::strerror(drives.last_errno());
  CanFrame f;
  EXPECT_EQ(receive(host, f, 20), CanStatus::kWouldBlock);  // a poll timeout, nothing queued
  const int rounds = static_cast<int>(labmm::test::case_count(1000));
  for (int i = 0; i < rounds; ++i) {
    const double rpm = (i - 500) * 10.25;
    ASSERT_EQ(host.try_send(cw::make_speed_set(3, rpm)), CanStatus::kOk) << i;
    ASSERT_EQ(receive(drives, f, 1000), CanStatus::kOk) << i;
    cw::PumaMessage m;
    ASSERT_TRUE(cw::parse(f, m));
    double back = 0.0;
    ASSERT_TRUE(m.q16(back));
    ASSERT_EQ(back, rpm);
    // The drive answers a speed poll on the same identifier.
    std::uint8_t p[4];
    cw::put_le32(p, cw::to_q16_16(rpm));
    ASSERT_EQ(
        drives.try_send(cw::make_frame(cw::ApiClass::kStatus, cw::status_api::kSpeed, 3, p, 4)),
        CanStatus::kOk);
    ASSERT_EQ(receive(host, f, 1000), CanStatus::kOk) << i;
    ASSERT_TRUE(cw::parse(f, m));
    ASSERT_EQ(m.api_class, cw::ApiClass::kStatus);
    ASSERT_TRUE(m.q16(back));
    ASSERT_EQ(back, rpm);
  }
  EXPECT_EQ(host.stats().sent, static_cast<std::uint64_t>(rounds));
  EXPECT_EQ(host.stats().received, static_cast<std::uint64_t>(rounds));
}

TEST(SocketCanOnVcan, KernelFiltersAndErrorMask) {
  lx::SocketCanPort host(host_options());   // Puma frames + bus-off/restarted/... errors
  lx::SocketCanPort deaf(open_options(0));  // no error frames at all
  lx::SocketCanPort injector(open_options(0));
  ASSERT_TRUE(host.open());
  ASSERT_TRUE(deaf.open());
  ASSERT_TRUE(injector.open());
  CanFrame std_frame;
  std_frame.id = 0x123;
  std_frame.len = 1;
  CanFrame other = cw::make_speed_set(3, 1.0);
  other.id = (other.id & 0xFFFFu) | (7u << 16) | (2u << 24);  // another manufacturer
  ASSERT_EQ(injector.try_send(std_frame), CanStatus::kOk);
  ASSERT_EQ(injector.try_send(other), CanStatus::kOk);
  ASSERT_EQ(injector.try_send(cw::make_speed_set(4, 2.0)), CanStatus::kOk);
  CanFrame f;
  ASSERT_EQ(receive(host, f, 1000), CanStatus::kOk);
  EXPECT_EQ(f.id, cw::puma_id(cw::ApiClass::kSpeed, cw::speed_api::kSet, 4));
  EXPECT_EQ(receive(host, f, 50), CanStatus::kWouldBlock);
  // The deaf port has no filter: it sees all three data frames.
  int seen = 0;
  while (receive(deaf, f, 50) == CanStatus::kOk) ++seen;
  EXPECT_EQ(seen, 3);
  // An error frame (CAN_ERR_FLAG) written from a raw socket: only error-mask subscribers see it.
  CanFrame busoff;
  busoff.error = true;
  busoff.id = CAN_ERR_BUSOFF;
  busoff.len = CAN_ERR_DLC;
  ASSERT_EQ(injector.try_send(busoff), CanStatus::kOk) << std::strerror(injector.last_errno());
  ASSERT_EQ(receive(host, f, 1000), CanStatus::kOk);
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  EXPECT_EQ(receive(deaf, f, 50), CanStatus::kWouldBlock);
  EXPECT_EQ(host.stats().error_frames, 1u);
}

// The base controller with four simulated drives on the same vcan0, stepped in virtual time;
// each period the frames are given time to cross the kernel (poll) before the other side runs.
struct VcanRig {
  cw::BaseConfig config;
  lx::SocketCanPort host{host_options()};
  lx::SocketCanPort drive_side{open_options(0)};
  lx::SocketCanPort injector{open_options(0)};
  labmm::drivers::sim::puma::SimPumaBus bus{drive_side, config};
  cw::BaseController controller{host, config};
  std::int64_t now_ns = 1'000'000'000;

  bool open() { return host.open() && drive_side.open() && injector.open(); }
  void cycle(double vx) {
    controller.set_command({now_ns, vx, 0.0, 0.0});
    controller.step(now_ns);
    // Let the drives see everything the controller sent, then answer.
    while (drive_side.wait_readable(5)) bus.step(now_ns + 1'000'000);
    bus.step(now_ns + 1'000'000);
    host.wait_readable(5);
    now_ns += config.control_period_ns;
    bus.step(now_ns);
  }
  bool run_until(BaseMode mode, int max_periods, double vx) {
    for (int i = 0; i < max_periods && controller.state().mode != mode; ++i) cycle(vx);
    return controller.state().mode == mode;
  }
};

TEST(BaseControllerOnVcan, ConfiguresDrivesFaultsAndRecovers) {
  VcanRig rig;
  ASSERT_TRUE(rig.open());
  rig.controller.start(rig.now_ns);
  rig.bus.step(rig.now_ns);
  // Start-up: configured and verified over the kernel stack.
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, 60, 0.0));
  EXPECT_EQ(rig.controller.state().configurations, 1u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(rig.bus.drive(i).encoder_lines(), 1024);
  // Commands and feedback.
  for (int i = 0; i < 75; ++i) rig.cycle(0.4);
  const double w = 0.4 / rig.config.geometry.wheel_radius_m;
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(rig.controller.state().wheel_speed_radps[i], w, 0.02 * w) << i;
  }
  EXPECT_GT(rig.controller.odometry().x_m, 0.4);
  EXPECT_LT(rig.bus.drive(1).motor_rpm(), 0.0);  // mirrored drive

  // Bus-off: an error frame as the CAN controller would report it, then its restart.
  CanFrame err;
  err.error = true;
  err.len = CAN_ERR_DLC;
  err.id = CAN_ERR_BUSOFF;
  ASSERT_EQ(rig.injector.try_send(err), CanStatus::kOk);
  rig.host.wait_readable(100);
  rig.cycle(0.4);
  ASSERT_EQ(rig.controller.state().mode, BaseMode::kBusOff);
  EXPECT_EQ(rig.controller.state().bus_offs, 1u);
  err.id = CAN_ERR_RESTARTED;
  ASSERT_EQ(rig.injector.try_send(err), CanStatus::kOk);
  rig.host.wait_readable(100);
  ASSERT_TRUE(rig.run_until(BaseMode::kConfiguring, 5, 0.4));
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, 60, 0.4));
  EXPECT_EQ(rig.controller.state().configurations, 2u);

  // The link taken down: ENETDOWN, then the port reopens once it is up again.
  ASSERT_TRUE(set_link(false)) << std::strerror(errno);
  ASSERT_TRUE(rig.run_until(BaseMode::kLinkDown, 5, 0.4));
  for (int i = 0; i < 5; ++i) rig.cycle(0.4);
  EXPECT_EQ(rig.controller.state().mode, BaseMode::kLinkDown);
  EXPECT_GT(rig.host.stats().net_down, 0u);
  ASSERT_TRUE(set_link(true)) << std::strerror(errno);
  ASSERT_TRUE(rig.run_until(BaseMode::kRunning, 80, 0.4));
  EXPECT_GE(rig.host.stats().reopens, 1u);
  EXPECT_EQ(rig.controller.state().link_downs, 1u);
  EXPECT_EQ(rig.controller.state().configurations, 3u);
  for (int i = 0; i < 60; ++i) rig.cycle(0.4);
  EXPECT_NEAR(rig.controller.state().wheel_speed_radps[0], w, 0.02 * w);
}

}  // namespace
