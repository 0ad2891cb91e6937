// The Hand-E driver with libmodbus RTU (ModbusRtuPort, its I/O thread) opening the slave side of
// an openpty-style pair, and the simulated Hand-E answering on the master side in its own thread:
// the bytes on the pty are the bytes of the RS-485 line.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "labmm/drivers/gripper/hande_driver.hpp"
#include "labmm/drivers/gripper/hande_faults.hpp"
#include "labmm/drivers/gripper/modbus_rtu_port.hpp"
#include "labmm/drivers/linux/pty_pair.hpp"
#include "labmm/drivers/sim/hande/hande_server_thread.hpp"

namespace g = labmm::drivers::gripper;
namespace sim = labmm::drivers::sim;
namespace rt = labmm::core::runtime;
using rt::GripperCommandResult;
using rt::GripperError;
using rt::GripperState;
using Server = sim::HandeServerThread;

namespace {

constexpr std::int64_t kMs = 1'000'000;

class HandePty : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    pty_ = labmm::drivers::linux::PtyPair::open(error);
    ASSERT_NE(pty_, nullptr) << error;
    sim::SimulatedHandeConfig sc;
    sc.activation_duration_ns = 100 * kMs;
    server_ = std::make_unique<Server>(*pty_, sc, 9);
    cfg_.device = pty_->slave_path();
    cfg_.response_timeout_ns = 250 * kMs;  // generous: CI machines are loaded
    cfg_.poll_period_ns = 5 * kMs;
    cfg_.activation_timeout_ns = 2000 * kMs;
    cfg_.motion_timeout_margin_ns = 1000 * kMs;
    port_ = g::ModbusRtuPort::open(cfg_, error);
    ASSERT_NE(port_, nullptr) << error;
    driver_ = std::make_unique<g::HandeDriver>(*port_, cfg_);
    t0_ = std::chrono::steady_clock::now();
  }
  void TearDown() override {
    driver_.reset();
    port_.reset();  // joins the I/O thread before the server goes
    server_.reset();
    pty_.reset();
  }

  std::int64_t now_ns() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() -
                                                                t0_)
        .count();
  }
  // Steps the driver at 1 kHz, as a task would at its own rate.
  void run_command(std::int64_t max_ms = 3000) {
    const std::int64_t end = now_ns() + max_ms * kMs;
    while (driver_->busy() && now_ns() < end) tick();
  }
  void run_for(std::int64_t ms) {
    const std::int64_t end = now_ns() + ms * kMs;
    while (now_ns() < end) tick();
  }
  void tick() {
    driver_->step(now_ns());
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  void activate() {
    driver_->activate();
    run_command();
    ASSERT_EQ(driver_->status().command_result, GripperCommandResult::kDone)
        << g::error_message(driver_->status().error);
  }

  std::unique_ptr<labmm::drivers::linux::PtyPair> pty_;
  std::unique_ptr<Server> server_;
  g::HandeConfig cfg_;
  std::unique_ptr<g::ModbusRtuPort> port_;
  std::unique_ptr<g::HandeDriver> driver_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

TEST_F(HandePty, Activates) {
  activate();
  const auto& s = driver_->status();
  EXPECT_TRUE(s.activated);
  EXPECT_EQ(s.state, GripperState::kReady);
  EXPECT_NEAR(s.opening_m, 0.050, 1e-9);
  EXPECT_GT(s.exchanges_ok, 3U);
  EXPECT_EQ(s.crc_errors, 0U);
  EXPECT_EQ(s.timeouts, 0U);
}

TEST_F(HandePty, ClosesOnNothingThenOpens) {
  activate();
  ASSERT_TRUE(driver_->close(0.15, 60));
  run_command();
  auto s = driver_->status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_EQ(s.object, rt::GripperObject::kAtRequest);
  EXPECT_FALSE(s.holding);
  EXPECT_NEAR(s.opening_m, 0.0, 1e-9);
  ASSERT_TRUE(driver_->open(0.15, 60));
  run_command();
  s = driver_->status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_NEAR(s.opening_m, 0.050, 1e-9);
  EXPECT_EQ(s.timeouts, 0U);
}

TEST_F(HandePty, ClosesOnAnObject) {
  server_->with([](sim::SimulatedHande& h, auto&, auto&) { h.set_object_width_m(0.020); });
  activate();
  ASSERT_TRUE(driver_->close(0.15, 120));
  run_command();
  const auto& s = driver_->status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_TRUE(s.holding);
  EXPECT_NEAR(s.opening_m, 0.020, 0.05 / 255);
  EXPECT_GT(s.current_a, 0.0);
}

TEST_F(HandePty, FaultAndItsRecovery) {
  activate();
  ASSERT_TRUE(driver_->close(0.02, 60));  // slow: 2.5 s for the stroke
  run_for(100);
  server_->with([](sim::SimulatedHande& h, auto&, auto&) { h.inject_fault(g::kFaultOvercurrent); });
  run_command();
  auto s = driver_->status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kFailed);
  EXPECT_EQ(s.error, GripperError::kFault);
  EXPECT_EQ(s.fault_gflt, g::kFaultOvercurrent);
  EXPECT_EQ(s.recovery, rt::GripperRecovery::kReactivate);
  activate();  // reset + rising edge of rACT
  EXPECT_EQ(driver_->status().fault_gflt, 0);
  ASSERT_TRUE(driver_->close(0.15, 60));
  run_command();
  EXPECT_EQ(driver_->status().command_result, GripperCommandResult::kDone);
}

TEST_F(HandePty, AGripperThatStopsAnsweringTimesOutClearly) {
  activate();
  server_->with([](auto&, auto&, sim::HandeStreamServer& srv) { srv.set_silent(true); });
  const std::int64_t t0 = now_ns();
  ASSERT_TRUE(driver_->close(0.15, 60));
  run_command();
  const std::int64_t took_ns = now_ns() - t0;
  auto s = driver_->status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kFailed);
  EXPECT_EQ(s.error, GripperError::kNoAnswer);
  EXPECT_EQ(s.state, GripperState::kNoAnswer);
  EXPECT_EQ(s.timeouts, 3U);  // the first try and max_retries = 2 re-sends
  EXPECT_EQ(s.retries, 2U);
  // Three response timeouts of 250 ms, not seconds.
  EXPECT_GE(took_ns, 750 * kMs);
  EXPECT_LT(took_ns, 3000 * kMs);
  EXPECT_NE(std::string(g::error_message(s.error)).find("does not answer"), std::string::npos);
  // It answers again: the driver's polling brings the state back.
  server_->with([](auto&, auto&, sim::HandeStreamServer& srv) { srv.set_silent(false); });
  run_for(200);
  EXPECT_NE(driver_->status().state, GripperState::kNoAnswer);
}

TEST_F(HandePty, ACorruptedFrameIsCountedAndRetried) {
  activate();
  std::uint32_t answered_before = 0;
  server_->with([&](auto&, auto&, sim::HandeStreamServer& srv) {
    answered_before = srv.stats().responses;
    srv.corrupt_next(1);
  });
  ASSERT_TRUE(driver_->close(0.15, 60));
  run_command();
  const auto& s = driver_->status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_EQ(s.crc_errors, 1U);  // libmodbus saw EMBBADCRC
  EXPECT_GE(s.retries, 1U);
  EXPECT_EQ(s.timeouts, 0U);
  std::uint32_t corrupted = 0;
  server_->with([&](auto&, auto&, sim::HandeStreamServer& srv) {
    corrupted = srv.stats().corrupted;
    EXPECT_GT(srv.stats().responses, answered_before + 1);
  });
  EXPECT_EQ(corrupted, 1U);
}

TEST_F(HandePty, ADeviceThatGoesAwayIsReportedNotHungOn) {
  activate();
  // The far side of the line disappears (a bridge process dies): the slave side then fails
  // every read and write with EIO, and reopening it fails.
  server_->with([&](auto&, auto&, auto&) { pty_->close(); });
  const std::int64_t t0 = now_ns();
  ASSERT_TRUE(driver_->open(0.15, 60));
  run_command();
  const auto& s = driver_->status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kFailed);
  EXPECT_EQ(s.error, GripperError::kNoAnswer);
  EXPECT_EQ(s.state, GripperState::kNoAnswer);
  EXPECT_LT(now_ns() - t0, 1500 * kMs);
  EXPECT_GE(s.io_errors, 3U);  // the first try and two re-sends, each after a failed reopen
  run_for(50);                 // keeps polling (and failing) without hanging the caller
  EXPECT_EQ(driver_->status().state, GripperState::kNoAnswer);
}

TEST_F(HandePty, BadRegisterGetsAModbusException) {
  // Straight through the port: libmodbus decodes the simulated gripper's exception response.
  rt::RegisterRequest r;
  r.op = rt::RegisterOp::kReadHolding;
  r.address = 0x0100;
  r.count = 3;
  ASSERT_TRUE(port_->try_start(r, 0));
  EXPECT_FALSE(port_->try_start(r, 0));  // one exchange at a time
  rt::RegisterReply reply;
  const std::int64_t end = now_ns() + 1000 * kMs;
  while (!port_->try_complete(reply, 0) && now_ns() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(reply.status, rt::RegisterStatus::kException);
  EXPECT_EQ(reply.exception_code, 2);  // illegal data address
  EXPECT_FALSE(port_->busy());
}
