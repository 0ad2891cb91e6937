// The simulated Hand-E on a byte stream, with an in-memory stream that hands bytes over in
// small pieces and accepts short writes: framing across reads, answers across writes, and the
// injected link faults (silence, corruption).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "labmm/drivers/gripper/hande_registers.hpp"
#include "labmm/drivers/gripper/rtu_codec.hpp"
#include "labmm/drivers/sim/hande/hande_stream_server.hpp"

namespace g = labmm::drivers::gripper;
namespace sim = labmm::drivers::sim;
namespace rt = labmm::core::runtime;

namespace {

constexpr std::int64_t kMs = 1'000'000;

class ChunkyStream final : public rt::ByteStream {
 public:
  std::size_t read_chunk = 3;
  std::size_t write_chunk = 4;
  std::deque<std::uint8_t> to_server;
  std::vector<std::uint8_t> from_server;

  rt::IoResult read_some(std::span<std::byte> out) override {
    if (to_server.empty() || block_next_read_) {
      block_next_read_ = false;
      return {0, rt::IoStatus::kWouldBlock};
    }
    block_next_read_ = true;  // one piece per poll: the rest "has not arrived yet"
    const std::size_t n = std::min({out.size(), read_chunk, to_server.size()});
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = static_cast<std::byte>(to_server.front());
      to_server.pop_front();
    }
    return {n, rt::IoStatus::kOk};
  }
  rt::IoResult write_some(std::span<const std::byte> in) override {
    if (block_next_write_) {
      block_next_write_ = false;
      return {0, rt::IoStatus::kWouldBlock};
    }
    block_next_write_ = true;  // every other call is refused: a full pipe
    const std::size_t n = std::min(in.size(), write_chunk);
    for (std::size_t i = 0; i < n; ++i) from_server.push_back(static_cast<std::uint8_t>(in[i]));
    return {n, rt::IoStatus::kOk};
  }
  bool is_open() const override { return true; }
  void close() override {}

 private:
  bool block_next_write_ = false;
  bool block_next_read_ = false;
};

struct Rig {
  Rig() : hande(sim::SimulatedHandeConfig{}), slave(hande, 9), server(stream, slave, 2 * kMs) {}
  void send_read() {
    std::array<std::uint8_t, g::kRtuMaxFrame> f{};
    const std::size_t n = g::encode_read_request(9, g::kStatusAddress, 3, f);
    stream.to_server.insert(stream.to_server.end(), f.begin(), f.begin() + n);
  }
  void send_activate() {
    std::array<std::uint8_t, g::kRtuMaxFrame> f{};
    g::HandeCommand c;
    c.activate = true;
    const auto regs = g::encode_command(c);
    const std::size_t n = g::encode_write_request(9, g::kCommandAddress, regs, f);
    stream.to_server.insert(stream.to_server.end(), f.begin(), f.begin() + n);
  }
  void poll(int times) {
    for (int i = 0; i < times; ++i) server.poll(t += 100'000);
  }
  g::RtuParse parse(std::uint8_t function, g::RtuFrame& f) {
    std::size_t len = 0;
    return g::parse_rtu_response(stream.from_server, function, f, len);
  }

  ChunkyStream stream;
  sim::SimulatedHande hande;
  sim::HandeRtuSlave slave;
  sim::HandeStreamServer server;
  std::int64_t t = 0;
};

}  // namespace

TEST(HandeStreamServer, FramesAcrossReadsAndAnswersAcrossShortWrites) {
  Rig rig;
  rig.send_read();
  rig.poll(2);  // 6 of the 8 request bytes so far
  EXPECT_TRUE(rig.stream.from_server.empty());
  rig.poll(10);
  ASSERT_EQ(rig.stream.from_server.size(), 11U);  // written 4 bytes at a time, every other call
  g::RtuFrame f;
  ASSERT_EQ(rig.parse(g::kFunctionReadHolding, f), g::RtuParse::kOk);
  EXPECT_EQ(f.count, 3);
  EXPECT_EQ(rig.server.stats().responses, 1U);
}

TEST(HandeStreamServer, ASilentServerStillAppliesWritesWhenAsked) {
  Rig rig;
  rig.server.set_silent(true, /*apply=*/true);
  rig.send_activate();
  rig.poll(10);
  EXPECT_TRUE(rig.stream.from_server.empty());
  EXPECT_TRUE(rig.hande.command().activate);  // applied, answer swallowed
  EXPECT_EQ(rig.server.stats().swallowed, 1U);

  Rig off;
  off.server.set_silent(true, /*apply=*/false);
  off.send_activate();
  off.poll(10);
  EXPECT_TRUE(off.stream.from_server.empty());
  EXPECT_FALSE(off.hande.command().activate);  // a powered-off gripper
}

TEST(HandeStreamServer, CorruptsExactlyTheAnswersAskedFor) {
  Rig rig;
  rig.server.corrupt_next(1);
  rig.send_read();
  rig.poll(12);
  g::RtuFrame f;
  EXPECT_EQ(rig.parse(g::kFunctionReadHolding, f), g::RtuParse::kBadCrc);
  rig.stream.from_server.clear();
  rig.send_read();
  rig.poll(12);
  EXPECT_EQ(rig.parse(g::kFunctionReadHolding, f), g::RtuParse::kOk);
  EXPECT_EQ(rig.server.stats().corrupted, 1U);
}

TEST(HandeStreamServer, GarbageBeforeAFrameIsDroppedAtTheSilence) {
  Rig rig;
  for (std::uint8_t b : {0x09, 0x03, 0x07}) rig.stream.to_server.push_back(b);  // a torn request
  rig.poll(2);
  rig.t += 5 * kMs;  // silence longer than the gap
  rig.poll(1);
  EXPECT_EQ(rig.slave.stats().malformed + rig.slave.stats().crc_errors, 1U);
  rig.send_read();
  rig.poll(12);
  g::RtuFrame f;
  EXPECT_EQ(rig.parse(g::kFunctionReadHolding, f), g::RtuParse::kOk);
}
