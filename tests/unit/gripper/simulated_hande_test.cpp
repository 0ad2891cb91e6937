// The simulated Hand-E: register behaviour stepped on a manual clock, and its RTU slave.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "labmm/drivers/gripper/hande_faults.hpp"
#include "labmm/drivers/gripper/hande_registers.hpp"
#include "labmm/drivers/gripper/rtu_codec.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"
#include "labmm/drivers/sim/hande/rtu_frame_assembler.hpp"
#include "labmm/drivers/sim/hande/simulated_hande.hpp"

namespace g = labmm::drivers::gripper;
namespace sim = labmm::drivers::sim;

namespace {

constexpr std::int64_t kMs = 1'000'000;

sim::SimulatedHandeConfig config() {
  sim::SimulatedHandeConfig c;
  c.activation_duration_ns = 100 * kMs;
  return c;
}

void write(sim::SimulatedHande& h, const g::HandeCommand& c, std::int64_t t) {
  const auto regs = g::encode_command(c);
  ASSERT_EQ(h.write_registers(g::kCommandAddress, regs, t), 0);
}

g::HandeStatus read(sim::SimulatedHande& h, std::int64_t t) {
  std::array<std::uint16_t, 3> regs{};
  EXPECT_EQ(h.read_registers(g::kStatusAddress, 3, regs, t), 0);
  return g::decode_status(regs);
}

g::HandeCommand act() {
  g::HandeCommand c;
  c.activate = true;
  return c;
}

g::HandeCommand go(std::uint8_t position, std::uint8_t speed = 255, std::uint8_t force = 128) {
  g::HandeCommand c = act();
  c.go_to = true;
  c.position = position;
  c.speed = speed;
  c.force = force;
  return c;
}

void activate(sim::SimulatedHande& h, std::int64_t& t) {
  write(h, g::HandeCommand{}, t);
  write(h, act(), t);
  t += 100 * kMs;
  ASSERT_EQ(read(h, t).sta, g::kStaActivated);
}

}  // namespace

TEST(SimulatedHande, ActivatesOnARisingEdgeAfterItsDuration) {
  sim::SimulatedHande h(config());
  EXPECT_EQ(read(h, 0).sta, g::kStaReset);
  write(h, act(), 0);
  EXPECT_EQ(read(h, 50 * kMs).sta, g::kStaActivating);
  const auto s = read(h, 100 * kMs);
  EXPECT_EQ(s.sta, g::kStaActivated);
  EXPECT_TRUE(s.activated_echo);
  EXPECT_DOUBLE_EQ(h.opening_m(), 0.050);  // the activation ends fully open
}

TEST(SimulatedHande, FingersMoveAtTheRequestedSpeed) {
  sim::SimulatedHande h(config());
  std::int64_t t = 0;
  activate(h, t);
  write(h, go(255, 255), t);  // close at 0.15 m/s: 50 mm in 333 ms
  t += 100 * kMs;
  auto s = read(h, t);
  EXPECT_EQ(s.obj, 0);
  EXPECT_NEAR(h.opening_m(), 0.050 - 0.015, 1e-9);
  t += 240 * kMs;
  s = read(h, t);
  EXPECT_EQ(s.obj, 3);  // reached the request, nothing held
  EXPECT_DOUBLE_EQ(h.opening_m(), 0.0);
  EXPECT_EQ(s.position, 255);
  EXPECT_EQ(s.position_echo, 255);
}

TEST(SimulatedHande, StopsOnAnObjectWithObj2) {
  sim::SimulatedHande h(config());
  h.set_object_width_m(0.030);
  std::int64_t t = 0;
  activate(h, t);
  write(h, go(255, 0, 255), t);  // slowest speed, 0.02 m/s: 20 mm in 1 s
  t += 999 * kMs;
  EXPECT_EQ(read(h, t).obj, 0);
  t += 2 * kMs;
  const auto s = read(h, t);
  EXPECT_EQ(s.obj, 2);
  EXPECT_DOUBLE_EQ(h.opening_m(), 0.030);
  EXPECT_GT(s.current, 0);
  // The object is taken away: the fingers close on to the request.
  h.set_object_width_m(0.0);
  t += 10 * kMs;
  read(h, t);
  t += 2000 * kMs;
  EXPECT_EQ(read(h, t).obj, 3);
}

TEST(SimulatedHande, StopsOnContactWhileOpeningWithObj1) {
  sim::SimulatedHande h(config());
  std::int64_t t = 0;
  activate(h, t);
  write(h, go(255), t);
  t += 400 * kMs;
  h.set_opening_obstacle_m(0.020);
  write(h, go(0), t);
  t += 400 * kMs;
  EXPECT_EQ(read(h, t).obj, 1);
  EXPECT_DOUBLE_EQ(h.opening_m(), 0.020);
}

TEST(SimulatedHande, GoToBeforeActivationFaults) {
  sim::SimulatedHande h(config());
  write(h, go(255), 0);
  // rACT set without a prior activation is a rising edge: the action is delayed (0x05)...
  EXPECT_EQ(read(h, kMs).gflt, g::kFaultActionDelayed);
  // ...and runs once the activation is complete.
  EXPECT_EQ(read(h, 100 * kMs).gflt, 0);
  EXPECT_EQ(read(h, 500 * kMs).obj, 3);

  sim::SimulatedHande h2(config());
  g::HandeCommand c = go(255);
  c.activate = false;
  write(h2, c, 0);
  EXPECT_EQ(read(h2, kMs).gflt, 0);  // rACT = 0 is a reset: nothing happens
}

TEST(SimulatedHande, MajorFaultNeedsARisingEdgeOfRact) {
  sim::SimulatedHande h(config());
  std::int64_t t = 0;
  activate(h, t);
  write(h, go(255), t);
  t += 100 * kMs;
  h.inject_fault(g::kFaultOvercurrent);
  const double stopped_at = h.opening_m();
  t += 100 * kMs;
  EXPECT_EQ(read(h, t).gflt, g::kFaultOvercurrent);
  EXPECT_DOUBLE_EQ(h.opening_m(), stopped_at);  // it stopped
  write(h, go(0), t);                           // a new move does not clear it
  EXPECT_EQ(read(h, t + kMs).gflt, g::kFaultOvercurrent);
  write(h, g::HandeCommand{}, t);  // reset alone does not clear it either
  EXPECT_EQ(read(h, t + kMs).gflt, g::kFaultOvercurrent);
  write(h, act(), t + kMs);  // the rising edge does
  EXPECT_EQ(read(h, t + 2 * kMs).gflt, 0);
  EXPECT_EQ(read(h, t + 200 * kMs).sta, g::kStaActivated);
}

TEST(SimulatedHande, RejectsRegistersOutsideItsBlocks) {
  sim::SimulatedHande h(config());
  std::array<std::uint16_t, 3> regs{};
  EXPECT_EQ(h.read_registers(0x07D0, 4, regs, 0), 3);  // more than the buffer
  std::array<std::uint16_t, 8> big{};
  EXPECT_EQ(h.read_registers(0x07D0, 4, big, 0), 2);
  EXPECT_EQ(h.read_registers(0x0000, 1, regs, 0), 2);
  EXPECT_EQ(h.read_registers(0x03E8, 3, regs, 0), 0);                    // command block reads back
  EXPECT_EQ(h.write_registers(0x07D0, std::span(regs).first(1), 0), 2);  // status is read-only
  EXPECT_EQ(h.write_registers(0x03EA, std::span(regs).first(2), 0), 2);  // runs off the block
}

TEST(HandeRtuSlave, AnswersReadsWritesAndExceptions) {
  sim::SimulatedHande h(config());
  sim::HandeRtuSlave slave(h, 9);
  std::array<std::uint8_t, g::kRtuMaxFrame> req{};
  std::array<std::uint8_t, g::kRtuMaxFrame> resp{};
  g::RtuFrame f;
  std::size_t len = 0;

  std::size_t n = g::encode_read_request(9, 0x07D0, 3, req);
  std::size_t r = slave.handle(std::span(req.data(), n), 0, resp);
  ASSERT_EQ(r, 11U);
  ASSERT_EQ(g::parse_rtu_response(std::span(resp.data(), r), 3, f, len), g::RtuParse::kOk);
  EXPECT_EQ(f.count, 3);

  n = g::encode_read_request(9, 0x0100, 3, req);  // a bad register
  r = slave.handle(std::span(req.data(), n), 0, resp);
  ASSERT_EQ(g::parse_rtu_response(std::span(resp.data(), r), 3, f, len), g::RtuParse::kOk);
  EXPECT_EQ(f.function, 0x83);
  EXPECT_EQ(f.exception_code, 2);

  // Function 4 (read input registers) is not one the gripper implements.
  std::vector<std::uint8_t> fc4{9, 4, 0x07, 0xD0, 0, 3};
  const auto crc = g::crc16_modbus(fc4);
  fc4.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  fc4.push_back(static_cast<std::uint8_t>(crc >> 8));
  r = slave.handle(fc4, 0, resp);
  ASSERT_EQ(r, 5U);
  EXPECT_EQ(resp[1], 0x84);
  EXPECT_EQ(resp[2], 1);  // illegal function

  // Another slave's frame and a corrupted one get no answer, as on a shared RS-485 bus.
  n = g::encode_read_request(7, 0x07D0, 3, req);
  EXPECT_EQ(slave.handle(std::span(req.data(), n), 0, resp), 0U);
  n = g::encode_read_request(9, 0x07D0, 3, req);
  req[3] ^= 0x40;
  EXPECT_EQ(slave.handle(std::span(req.data(), n), 0, resp), 0U);
  EXPECT_EQ(slave.stats().crc_errors, 1U);
  EXPECT_EQ(slave.stats().other_slave, 1U);
  EXPECT_EQ(slave.stats().exceptions, 2U);

  // A write is applied and echoed.
  const auto regs = g::encode_command(act());
  n = g::encode_write_request(9, 0x03E8, regs, req);
  r = slave.handle(std::span(req.data(), n), 0, resp);
  ASSERT_EQ(g::parse_rtu_response(std::span(resp.data(), r), 16, f, len), g::RtuParse::kOk);
  EXPECT_EQ(f.address, 0x03E8);
  EXPECT_EQ(f.count, 3);
  EXPECT_TRUE(h.command().activate);
}

TEST(RtuFrameAssembler, CutsFramesByLengthAndBySilence) {
  sim::RtuFrameAssembler a(2 * kMs);
  std::array<std::uint8_t, g::kRtuMaxFrame> buf{};
  std::array<std::uint8_t, g::kRtuMaxFrame> out{};
  const std::size_t n1 = g::encode_read_request(9, 0x07D0, 3, buf);
  // Two frames back to back, split at an odd place.
  std::vector<std::uint8_t> stream(buf.begin(), buf.begin() + n1);
  const auto regs = g::encode_command(act());
  const std::size_t n2 = g::encode_write_request(9, 0x03E8, regs, buf);
  stream.insert(stream.end(), buf.begin(), buf.begin() + n2);
  a.push(std::span(stream.data(), 5), 0);
  EXPECT_EQ(a.pop(0, out), 0U);
  a.push(std::span(stream.data() + 5, stream.size() - 5), 0);
  EXPECT_EQ(a.pop(0, out), n1);
  EXPECT_EQ(a.pop(0, out), n2);
  EXPECT_EQ(a.pop(0, out), 0U);
  // A partial frame followed by silence is handed over whole (the slave then drops it).
  a.push(std::span(stream.data(), 4), 10 * kMs);
  EXPECT_EQ(a.pop(11 * kMs, out), 0U);
  EXPECT_EQ(a.pop(12 * kMs, out), 4U);
  EXPECT_EQ(a.buffered(), 0U);
}
