// The PC-side servers (reverse, trajectory, script command, script sender) on loopback TCP: one
// client at a time as UR's driver has it, but a controller that reconnects at once is let in
// (its old connection's departure is noticed before a newcomer is refused), only the configured
// controller address gets in, and a flooding peer cannot hold ControlServer::step.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <string>
#include <thread>

#include "labmm/drivers/linux/tcp_server_stream.hpp"
#include "labmm/drivers/ur/control_server.hpp"
#include "raw_tcp_client.hpp"

namespace {

using labmm::core::runtime::IoStatus;
using labmm::core::runtime::OpenStatus;
using labmm::drivers::linux::TcpServerStream;
using labmm::test::RawTcpClient;

// Below the ephemeral range (32768-60999), so no outgoing connection holds it.
constexpr std::uint16_t kPort = 31000;

// What the server read from its client (step_until collects it).
std::string g_received;

// Steps the server as ControlServer does (open_step, then read) until `pred` or ~1 s.
template <typename Pred>
bool step_until(TcpServerStream& s, Pred pred) {
  std::array<std::byte, 64> buf{};
  for (int i = 0; i < 500; ++i) {
    if (s.open_step() == OpenStatus::kConnected) {
      const auto r = s.read_some(buf);
      if (r.status == IoStatus::kOk) {
        g_received.append(reinterpret_cast<const char*>(buf.data()), r.bytes);
      }
      if (r.status == IoStatus::kClosed || r.status == IoStatus::kError) {
        s.close();
      }
    }
    if (pred()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

TEST(UrPcServer, AControllerThatReconnectsAtOnceGetsIn) {
  TcpServerStream server("127.0.0.1", kPort);
  ASSERT_EQ(server.open_step(), OpenStatus::kInProgress);
  RawTcpClient a;
  ASSERT_TRUE(a.connect(kPort));
  ASSERT_TRUE(step_until(server, [&] { return server.is_open(); }));
  for (int i = 0; i < 20; ++i) {
    a.close();
    RawTcpClient b;
    ASSERT_TRUE(b.connect(kPort));  // at once: the server has not read a's end yet
    ASSERT_TRUE(b.send_all("x"));
    g_received.clear();
    ASSERT_TRUE(step_until(
        server, [&] { return g_received == "x" || b.closed() || (b.recv_some(0), b.closed()); }));
    EXPECT_EQ(g_received, "x") << "reconnect " << i << " refused";
    a = std::move(b);
  }
  EXPECT_EQ(server.refused_clients(), 0U);
}

TEST(UrPcServer, ASecondClientIsStillRefusedWhileTheFirstStays) {
  TcpServerStream server("127.0.0.1", kPort + 1);
  server.open_step();
  RawTcpClient a;
  RawTcpClient b;
  ASSERT_TRUE(a.connect(kPort + 1));
  ASSERT_TRUE(step_until(server, [&] { return server.is_open(); }));
  ASSERT_TRUE(b.connect(kPort + 1));
  ASSERT_TRUE(step_until(server, [&] { return server.refused_clients() == 1; }));
  EXPECT_TRUE(b.recv_some(1000).empty());
  EXPECT_TRUE(b.closed());
  g_received.clear();
  ASSERT_TRUE(a.send_all("y"));
  EXPECT_TRUE(step_until(server, [&] { return g_received == "y"; }));
}

TEST(UrPcServer, OnlyTheControllerAddressGetsIn) {
  TcpServerStream server("127.0.0.1", kPort + 2, "127.0.0.2");
  server.open_step();
  RawTcpClient stranger;
  ASSERT_TRUE(stranger.connect(kPort + 2, "127.0.0.1", "127.0.0.1"));
  step_until(server, [&] { return server.listener().rejected_peers() == 1; });
  EXPECT_FALSE(server.is_open());
  EXPECT_TRUE(stranger.recv_some(1000).empty());
  EXPECT_TRUE(stranger.closed()) << "a stranger kept the controller's slot";
  RawTcpClient controller;
  ASSERT_TRUE(controller.connect(kPort + 2, "127.0.0.1", "127.0.0.2"));
  EXPECT_TRUE(step_until(server, [&] { return server.is_open(); }));
  EXPECT_EQ(server.listener().rejected_peers(), 1U);
}

TEST(UrPcServer, AServerBindsOnlyItsInterface) {
  TcpServerStream server("127.0.0.2", kPort + 3);
  ASSERT_EQ(server.open_step(), OpenStatus::kInProgress);
  RawTcpClient c;
  EXPECT_FALSE(c.connect(kPort + 3, "127.0.0.1"));
  EXPECT_TRUE(c.connect(kPort + 3, "127.0.0.2"));
}

// A stream that always has bytes (a peer sending without pause).
class EndlessStream final : public labmm::core::runtime::ConnectableStream {
 public:
  OpenStatus open_step() override { return OpenStatus::kConnected; }
  labmm::core::runtime::IoResult read_some(std::span<std::byte> out) override {
    if (++reads_ > 100000) {
      return {0, IoStatus::kWouldBlock};  // ends an unbounded reader eventually
    }
    for (auto& b : out) {
      b = std::byte{0};
    }
    return {out.size(), IoStatus::kOk};
  }
  labmm::core::runtime::IoResult write_some(std::span<const std::byte> in) override {
    return {in.size(), IoStatus::kOk};
  }
  bool is_open() const override { return true; }
  void close() override {}
  int reads_ = 0;
};

TEST(UrPcServer, AFloodingPeerCannotHoldTheStep) {
  EndlessStream s;
  labmm::drivers::ur::ControlServer server(s);
  EXPECT_TRUE(server.step());
  EXPECT_LE(s.reads_, labmm::drivers::ur::ControlServer::kReadsPerStep);
}

}  // namespace
