// TcpClientStream and TcpServerStream on loopback: bytes both ways, and the end of a connection
// reported the same way by both ends, whether the peer closed it or reset it (RST, as a
// controller that reboots or a cable pulled and replugged leaves it): kClosed, and a write to
// such a peer is kClosed too, never a SIGPIPE.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstring>
#include <thread>

#include "labmm/drivers/linux/tcp_client_stream.hpp"
#include "labmm/drivers/linux/tcp_server_stream.hpp"

namespace {

namespace lx = labmm::drivers::linux;
namespace rt = labmm::core::runtime;

// A port per test and process, so parallel ctest runs do not meet on one.
std::uint16_t test_port(int k) {
  return static_cast<std::uint16_t>(42000 + (::getpid() % 500) * 8 + k);
}

template <typename Pred>
bool eventually(Pred pred) {
  for (int i = 0; i < 2000; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

std::span<const std::byte> bytes(const char* s) {
  return {reinterpret_cast<const std::byte*>(s), std::strlen(s)};
}

// Sends an RST instead of a FIN when the socket is closed.
void reset_and_close(int fd) {
  const linger hard{1, 0};
  ASSERT_EQ(::setsockopt(fd, SOL_SOCKET, SO_LINGER, &hard, sizeof hard), 0);
  ::close(fd);
}

// A plain listening socket on loopback, for a peer the test controls byte by byte.
int raw_listener(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(port);
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0) << std::strerror(errno);
  EXPECT_EQ(::listen(fd, 1), 0);
  return fd;
}

int raw_connect(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(port);
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0) << std::strerror(errno);
  return fd;
}

rt::IoStatus read_status_when_ready(rt::ByteStream& s) {
  std::array<std::byte, 64> buf{};
  rt::IoResult r;
  eventually([&] {
    r = s.read_some(buf);
    return r.status != rt::IoStatus::kWouldBlock;
  });
  return r.status;
}

// Both ends of a loopback connection stepped until connected.
bool connect(lx::TcpServerStream& server, lx::TcpClientStream& client) {
  return eventually([&] {
    server.open_step();
    return client.open_step() == rt::OpenStatus::kConnected &&
           server.open_step() == rt::OpenStatus::kConnected;
  });
}

// `client` connected to a plain listener on `port` whose accepted end then resets the connection.
bool connect_then_reset_by_server(lx::TcpClientStream& client, std::uint16_t port) {
  const int listener = raw_listener(port);
  const bool connected =
      eventually([&] { return client.open_step() == rt::OpenStatus::kConnected; });
  const int peer = connected ? ::accept(listener, nullptr, nullptr) : -1;
  if (peer >= 0) reset_and_close(peer);
  ::close(listener);
  return peer >= 0;
}

TEST(TcpStreams, CarryBytesBothWaysWithoutBlocking) {
  lx::TcpServerStream server("127.0.0.1", test_port(0));
  lx::TcpClientStream client("127.0.0.1", test_port(0));
  ASSERT_TRUE(connect(server, client));
  std::array<std::byte, 64> buf{};
  EXPECT_EQ(server.read_some(buf).status, rt::IoStatus::kWouldBlock);  // nothing sent yet
  EXPECT_EQ(server.read_some({}).status, rt::IoStatus::kWouldBlock);   // an empty read is no EOF
  EXPECT_EQ(client.write_some(bytes("ping")).bytes, 4U);
  rt::IoResult r;
  ASSERT_TRUE(eventually([&] { return (r = server.read_some(buf)).bytes == 4; }));
  EXPECT_EQ(std::memcmp(buf.data(), "ping", 4), 0);
  EXPECT_EQ(server.write_some(bytes("pong!")).bytes, 5U);
  ASSERT_TRUE(eventually([&] { return (r = client.read_some(buf)).bytes == 5; }));
  EXPECT_EQ(std::memcmp(buf.data(), "pong!", 5), 0);
}

TEST(TcpStreams, AnOrderlyCloseIsClosedAfterThePendingBytes) {
  lx::TcpServerStream server("127.0.0.1", test_port(1));
  lx::TcpClientStream client("127.0.0.1", test_port(1));
  ASSERT_TRUE(connect(server, client));
  EXPECT_EQ(client.write_some(bytes("last")).bytes, 4U);
  client.close();
  std::array<std::byte, 64> buf{};
  rt::IoResult r;
  ASSERT_TRUE(eventually([&] { return (r = server.read_some(buf)).bytes == 4; }));
  EXPECT_EQ(read_status_when_ready(server), rt::IoStatus::kClosed);
}

TEST(TcpStreams, TheClientReportsAServerResetAsClosed) {
  lx::TcpClientStream client("127.0.0.1", test_port(2));
  ASSERT_TRUE(connect_then_reset_by_server(client, test_port(2)));
  EXPECT_EQ(read_status_when_ready(client), rt::IoStatus::kClosed);
  EXPECT_EQ(client.last_errno(), ECONNRESET);
}

TEST(TcpStreams, TheServerReportsAClientResetAsClosed) {
  lx::TcpServerStream server("127.0.0.1", test_port(3));
  ASSERT_NE(server.open_step(), rt::OpenStatus::kError);  // listening
  const int peer = raw_connect(test_port(3));
  ASSERT_TRUE(eventually([&] { return server.open_step() == rt::OpenStatus::kConnected; }));
  reset_and_close(peer);
  EXPECT_EQ(read_status_when_ready(server), rt::IoStatus::kClosed);
  EXPECT_EQ(server.last_errno(), ECONNRESET);
}

TEST(TcpStreams, WritingToAResetPeerIsClosedNotASignal) {
  lx::TcpClientStream client("127.0.0.1", test_port(4));
  ASSERT_TRUE(connect_then_reset_by_server(client, test_port(4)));
  // The RST may arrive after the first write is queued: writes end in kClosed (EPIPE or
  // ECONNRESET), and the process is still here (MSG_NOSIGNAL).
  rt::IoResult r;
  ASSERT_TRUE(eventually([&] {
    r = client.write_some(bytes("after"));
    return r.status != rt::IoStatus::kOk;
  }));
  EXPECT_EQ(r.status, rt::IoStatus::kClosed);
}

TEST(TcpStreams, UnconnectedStreamsRefuseIo) {
  lx::TcpServerStream server("127.0.0.1", test_port(5));
  lx::TcpClientStream client("127.0.0.1", test_port(5));
  std::array<std::byte, 8> buf{};
  EXPECT_EQ(server.read_some(buf).status, rt::IoStatus::kError);
  EXPECT_EQ(server.write_some(bytes("x")).status, rt::IoStatus::kError);
  EXPECT_EQ(client.read_some(buf).status, rt::IoStatus::kError);
  EXPECT_EQ(client.write_some(bytes("x")).status, rt::IoStatus::kError);
}

}  // namespace
