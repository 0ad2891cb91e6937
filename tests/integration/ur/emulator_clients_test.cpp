// The emulator's robot ports against hostile and ordinary clients over loopback TCP, as a real
// controller serves them: several clients per port, a client that reconnects at once gets in,
// idle clients of a full port make room, and floods on the dashboard and primary ports do not
// starve a well-formed RTDE client's stream (its package gaps are measured).
#include <gtest/gtest.h>
#include <poll.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "emulator_tcp_rig.hpp"
#include "labmm/drivers/ur/rtde_codec.hpp"
#include "raw_tcp_client.hpp"
#include "rtde_test_client.hpp"

namespace {

using labmm::test::EmulatorTcpRig;
using labmm::test::RawTcpClient;
using labmm::test::RtdeTestClient;
using Clock = std::chrono::steady_clock;
namespace rtde = labmm::drivers::ur::rtde;

constexpr const char* kGreeting = "Connected: Universal Robots Dashboard Server\n";

// The first primary package: int32 length, uint8 type 20 (ROBOT_MESSAGE) = VERSION.
bool got_version(RawTcpClient& c) {
  const auto head = c.recv_exact(5, 1000);
  return head.size() == 5 && static_cast<unsigned char>(head[4]) == 20;
}

TEST(UrEmulatorClients, SeveralClientsPerPortAtOnce) {
  EmulatorTcpRig rig(1900, 0.0);
  ASSERT_TRUE(rig.listening);
  std::vector<RawTcpClient> primary(3);
  for (auto& c : primary) {
    ASSERT_TRUE(c.connect(rig.port(30001, 1900)));
  }
  for (auto& c : primary) {
    EXPECT_TRUE(got_version(c)) << "a primary client was not served";
  }
  // Every client keeps its connection and its 10 Hz state stream.
  for (auto& c : primary) {
    EXPECT_FALSE(c.recv_some(1000).empty());
    EXPECT_FALSE(c.closed());
  }
  std::vector<RawTcpClient> dash(3);
  for (auto& c : dash) {
    ASSERT_TRUE(c.connect(rig.port(29999, 1900)));
    EXPECT_EQ(c.recv_line(1000), kGreeting);
  }
  for (auto& c : dash) {
    ASSERT_TRUE(c.send_all("robotmode\n"));
    EXPECT_EQ(c.recv_line(1000), "Robotmode: RUNNING\n");
  }
  std::vector<RtdeTestClient> clients(2);
  for (auto& c : clients) {
    ASSERT_TRUE(c.connect(rig.port(30004, 1900)));
    EXPECT_TRUE(c.handshake("timestamp,actual_q", 125.0));
  }
  for (auto& c : clients) {
    EXPECT_TRUE(c.expect(rtde::kDataPackage, 500).has_value());
  }
}

TEST(UrEmulatorClients, TwoRtdeClientsCannotShareAnInput) {
  EmulatorTcpRig rig(1910, 0.0);
  ASSERT_TRUE(rig.listening);
  RtdeTestClient a;
  RtdeTestClient b;
  ASSERT_TRUE(a.connect(rig.port(30004, 1910)));
  ASSERT_TRUE(b.connect(rig.port(30004, 1910)));
  for (auto* c : {&a, &b}) {
    ASSERT_TRUE(c->send(rtde::write_request_protocol_version(c->out(), 2)));
    ASSERT_TRUE(c->expect(rtde::kRequestProtocolVersion, 1000));
    ASSERT_TRUE(c->send(rtde::write_setup_inputs(c->out(), "input_int_register_24")));
  }
  const auto ra = a.expect(rtde::kSetupInputs, 1000);
  ASSERT_TRUE(ra);
  EXPECT_EQ(rtde::parse_setup_reply(RtdeTestClient::bytes(*ra), true)->types, "INT32");
  const auto rb = b.expect(rtde::kSetupInputs, 1000);
  ASSERT_TRUE(rb);
  EXPECT_EQ(rtde::parse_setup_reply(RtdeTestClient::bytes(*rb), true)->types, "IN_USE");
  // The owner leaves: the field is free again.
  a.tcp().close();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(b.send(rtde::write_setup_inputs(b.out(), "input_int_register_24")));
  const auto again = b.expect(rtde::kSetupInputs, 1000);
  ASSERT_TRUE(again);
  EXPECT_EQ(rtde::parse_setup_reply(RtdeTestClient::bytes(*again), true)->types, "INT32");
}

TEST(UrEmulatorClients, AClientThatReconnectsAtOnceGetsIn) {
  EmulatorTcpRig rig(1920, 0.0);
  ASSERT_TRUE(rig.listening);
  int served = 0;
  RawTcpClient c;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(c.connect(rig.port(29999, 1920)));
    served += c.recv_line(1000) == kGreeting ? 1 : 0;
    c.close();  // and at once again
  }
  EXPECT_EQ(served, 20);
  RawTcpClient p;
  int versions = 0;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(p.connect(rig.port(30001, 1920)));
    versions += got_version(p) ? 1 : 0;
    p.close();
  }
  EXPECT_EQ(versions, 20);
}

TEST(UrEmulatorClients, IdleClientsOfAFullPortMakeRoom) {
  EmulatorTcpRig rig(1930, 0.3);
  ASSERT_TRUE(rig.listening);
  std::vector<RawTcpClient> idle(EmulatorTcpRig::kSlots);
  for (auto& c : idle) {
    ASSERT_TRUE(c.connect(rig.port(29999, 1930)));
    ASSERT_EQ(c.recv_line(1000), kGreeting);  // then it says nothing
  }
  RawTcpClient real;
  const auto t0 = Clock::now();
  ASSERT_TRUE(real.connect(rig.port(29999, 1930)));
  EXPECT_EQ(real.recv_line(3000), kGreeting) << "idle clients kept a real one out";
  const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_LT(waited, 2.0);
  ASSERT_TRUE(real.send_all("robotmode\n"));
  EXPECT_EQ(real.recv_line(1000), "Robotmode: RUNNING\n");
  std::printf("newcomer served after %.3f s (idle limit 0.3 s)\n", waited);
}

TEST(UrEmulatorClients, ADashboardPipelineGetsEveryReply) {
  EmulatorTcpRig rig(1940, 0.0);
  ASSERT_TRUE(rig.listening);
  RawTcpClient c;
  ASSERT_TRUE(c.connect(rig.port(29999, 1940)));
  ASSERT_EQ(c.recv_line(1000), kGreeting);
  std::string batch;
  constexpr int kCommands = 1000;
  for (int i = 0; i < kCommands; ++i) {
    batch += "robotmode\n";
  }
  ASSERT_TRUE(c.send_all(batch));
  int replies = 0;
  std::string got;
  const auto end = Clock::now() + std::chrono::seconds(10);
  while (replies < kCommands && Clock::now() < end) {
    got += c.recv_some(500);
    for (auto nl = got.find('\n'); nl != std::string::npos; nl = got.find('\n')) {
      EXPECT_EQ(got.substr(0, nl), "Robotmode: RUNNING");
      got.erase(0, nl + 1);
      ++replies;
    }
  }
  EXPECT_EQ(replies, kCommands);
}

// Floods on the dashboard and primary ports, idle connections on every port and a client
// reconnecting in a loop, while a well-formed RTDE client streams at 250 Hz (4 ms): the stream
// keeps its rate.
TEST(UrEmulatorClients, FloodsIdleClientsAndReconnectsDoNotStarveTheRtdeStream) {
  constexpr int kOffset = 1950;
  EmulatorTcpRig rig(kOffset, 0.0);
  ASSERT_TRUE(rig.listening);
  std::vector<RawTcpClient> idle;
  for (int base : {29999, 30001, 30002, 30004}) {
    for (int i = 0; i < 2; ++i) {
      idle.emplace_back();
      ASSERT_TRUE(idle.back().connect(rig.port(base, kOffset)));
    }
  }
  RtdeTestClient client;
  ASSERT_TRUE(client.connect(rig.port(30004, kOffset)));
  ASSERT_TRUE(client.handshake("timestamp,actual_q,actual_qd,robot_mode", 250.0));

  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> flooded{0};
  auto flood = [&](int base) {
    RawTcpClient f;
    if (!f.connect(rig.port(base, kOffset))) {
      return;
    }
    const std::string lines(65536, '\n');
    while (!stop) {
      // As fast as the socket takes it (waiting for room, not spinning, so the test's own
      // threads do not take the cores from the controller cycle they measure).
      pollfd p{f.fd(), POLLOUT | POLLIN, 0};
      ::poll(&p, 1, 5);
      flooded += f.send_some(lines);
      f.recv_some(0);  // takes the replies, so the server always has work
    }
  };
  std::thread dash_flood(flood, 29999);
  std::thread prim_flood(flood, 30001);
  std::thread reconnects([&] {
    RawTcpClient c;
    for (int i = 0; i < 2000 && !stop; ++i) {
      if (c.connect(rig.port(29999, kOffset))) {
        c.recv_line(100);
      }
      c.close();
    }
  });

  std::vector<Clock::time_point> arrivals;
  const auto start = Clock::now();
  constexpr double kSeconds = 3.0;
  while (Clock::now() - start < std::chrono::duration<double>(kSeconds)) {
    auto f = client.next(500);
    if (!f) {
      break;
    }
    if (f->first == rtde::kDataPackage) {
      arrivals.push_back(Clock::now());
    }
  }
  stop = true;
  dash_flood.join();
  prim_flood.join();
  reconnects.join();

  ASSERT_GE(arrivals.size(), 2U);
  double max_gap_ms = 0.0;
  for (std::size_t i = 1; i < arrivals.size(); ++i) {
    max_gap_ms =
        std::max(max_gap_ms,
                 std::chrono::duration<double, std::milli>(arrivals[i] - arrivals[i - 1]).count());
  }
  const double expected = 250.0 * kSeconds;
  std::printf("RTDE packages %zu of %.0f, largest gap %.1f ms, flood %.1f MB\n", arrivals.size(),
              expected, max_gap_ms, static_cast<double>(flooded.load()) / 1e6);
  EXPECT_GE(static_cast<double>(arrivals.size()), 0.8 * expected);
  // A loaded 2-core VM can hold a thread for tens of ms; a starved cycle holds it for seconds.
  EXPECT_LT(max_gap_ms, 250.0);
  EXPECT_GT(flooded.load(), 1'000'000U) << "the flood did not flood";
}

}  // namespace
