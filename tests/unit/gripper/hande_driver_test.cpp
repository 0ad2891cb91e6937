// The Hand-E driver's state machine against the simulated Hand-E through the in-process RTU port
// (manual time, deterministic), and against scripted fake ports for what the simulation cannot
// easily produce (a stuck port, exceptions, a gripper that never stops).
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "labmm/drivers/gripper/hande_driver.hpp"
#include "labmm/drivers/gripper/hande_faults.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"
#include "labmm/drivers/sim/hande/sim_register_port.hpp"
#include "labmm/drivers/sim/hande/simulated_hande.hpp"

namespace g = labmm::drivers::gripper;
namespace sim = labmm::drivers::sim;
namespace rt = labmm::core::runtime;
using rt::GripperCommandResult;
using rt::GripperError;
using rt::GripperState;

namespace {

constexpr std::int64_t kMs = 1'000'000;

// Records every request on its way to the simulated gripper.
class RecordingPort final : public rt::RegisterPort {
 public:
  explicit RecordingPort(rt::RegisterPort& inner) : inner_(inner) {}
  bool try_start(const rt::RegisterRequest& r, std::int64_t now_ns) override {
    const bool ok = inner_.try_start(r, now_ns);
    if (ok) requests.push_back(r);
    return ok;
  }
  bool try_complete(rt::RegisterReply& reply, std::int64_t now_ns) override {
    return inner_.try_complete(reply, now_ns);
  }
  bool busy() const override { return inner_.busy(); }
  std::vector<rt::RegisterRequest> requests;

 private:
  rt::RegisterPort& inner_;
};

g::HandeConfig driver_config() {
  g::HandeConfig c;
  c.poll_period_ns = 10 * kMs;
  c.activation_timeout_ns = 1000 * kMs;
  c.motion_timeout_margin_ns = 500 * kMs;
  c.exchange_timeout_ns = 200 * kMs;
  return c;
}

struct Rig {
  explicit Rig(std::int64_t activation_ns = 100 * kMs, g::HandeConfig cfg = driver_config())
      : hande([&] {
          sim::SimulatedHandeConfig c;
          c.activation_duration_ns = activation_ns;
          return c;
        }()),
        slave(hande, 9),
        port(slave),
        recording(port),
        driver(recording, cfg) {}

  // Steps the driver every millisecond until the command is no longer pending (or max_ms).
  void run_command(std::int64_t max_ms = 5000) {
    for (std::int64_t i = 0; i < max_ms && driver.busy(); ++i) tick();
  }
  void run_for(std::int64_t ms) {
    for (std::int64_t i = 0; i < ms; ++i) tick();
  }
  void tick() {
    t += kMs;
    driver.step(t);
  }
  void activate() {
    driver.activate();
    run_command();
    ASSERT_EQ(driver.status().command_result, GripperCommandResult::kDone);
  }

  sim::SimulatedHande hande;
  sim::HandeRtuSlave slave;
  sim::SimRegisterPort port;
  RecordingPort recording;
  g::HandeDriver driver;
  std::int64_t t = 0;
};

}  // namespace

TEST(HandeDriver, ActivationResetsThenRaisesRact) {
  Rig rig;
  rig.driver.activate();
  EXPECT_EQ(rig.driver.status().state, GripperState::kActivating);
  rig.run_command();
  const auto& s = rig.driver.status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_EQ(s.state, GripperState::kReady);
  EXPECT_TRUE(s.activated);
  EXPECT_NEAR(s.opening_m, 0.050, 1e-9);
  // The writes, in order: zeros (reset), then rACT alone: a rising edge.
  std::vector<std::uint16_t> action_writes;
  for (const auto& r : rig.recording.requests) {
    if (r.op != rt::RegisterOp::kWriteMultiple) continue;
    EXPECT_EQ(r.address, g::kCommandAddress);
    EXPECT_EQ(r.count, 3);
    action_writes.push_back(r.values[0]);
  }
  EXPECT_EQ(action_writes, (std::vector<std::uint16_t>{0x0000, 0x0100}));
  // It took the simulated activation time, not much more (one poll period of slack).
  EXPECT_GE(rig.t, 100 * kMs);
  EXPECT_LE(rig.t, 130 * kMs);
}

TEST(HandeDriver, OpensAndClosesOnNothing) {
  Rig rig;
  rig.activate();
  ASSERT_TRUE(rig.driver.close(0.15, 60.0));
  EXPECT_EQ(rig.driver.status().state, GripperState::kMoving);
  rig.run_command();
  auto s = rig.driver.status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_EQ(s.object, rt::GripperObject::kAtRequest);
  EXPECT_FALSE(s.holding);
  EXPECT_NEAR(s.opening_m, 0.0, 1e-9);
  ASSERT_TRUE(rig.driver.open(0.15, 60.0));
  rig.run_command();
  s = rig.driver.status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_NEAR(s.opening_m, 0.050, 1e-9);
  EXPECT_EQ(s.state, GripperState::kReady);
}

TEST(HandeDriver, ClosesOnAnObjectAndHoldsIt) {
  Rig rig;
  rig.hande.set_object_width_m(0.032);
  rig.activate();
  const std::int64_t t0 = rig.t;
  ASSERT_TRUE(rig.driver.close(0.02, 100.0));
  rig.run_command();
  const auto& s = rig.driver.status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_TRUE(s.holding);
  EXPECT_EQ(s.object, rt::GripperObject::kContactClosing);
  // gPO is a byte: the opening is known to one step of the stroke (0.2 mm).
  EXPECT_NEAR(s.opening_m, 0.032, 0.05 / 255);
  EXPECT_GT(s.current_a, 0.0);
  // 18 mm at 20 mm/s: 0.9 s, seen within a poll period or two.
  EXPECT_GE(rig.t - t0, 900 * kMs);
  EXPECT_LE(rig.t - t0, 930 * kMs);
}

TEST(HandeDriver, ANewCommandReplacesOneWhoseWriteIsInFlight) {
  Rig rig;
  rig.hande.set_object_width_m(0.010);
  rig.activate();
  ASSERT_TRUE(rig.driver.close(0.15, 60));
  rig.tick();  // the close write is in flight
  ASSERT_TRUE(rig.driver.open(0.15, 60));
  rig.run_command();
  auto s = rig.driver.status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_NEAR(s.opening_m, 0.050, 1e-9);  // the open was written, and waited for
  EXPECT_EQ(rig.recording.requests.back().op, rt::RegisterOp::kReadHolding);

  // An activation asked while a move write is in flight still resets first.
  ASSERT_TRUE(rig.driver.close(0.15, 60));
  rig.tick();
  rig.driver.activate();
  const std::size_t from = rig.recording.requests.size();
  rig.run_command();
  EXPECT_EQ(rig.driver.status().command_result, GripperCommandResult::kDone);
  std::vector<std::uint16_t> action_writes;
  for (std::size_t i = from; i < rig.recording.requests.size(); ++i) {
    const auto& r = rig.recording.requests[i];
    if (r.op == rt::RegisterOp::kWriteMultiple) action_writes.push_back(r.values[0]);
  }
  EXPECT_EQ(action_writes, (std::vector<std::uint16_t>{0x0000, 0x0100}));
}

TEST(HandeDriver, RefusesArgumentsOutsideTheRanges) {
  Rig rig;
  rig.activate();
  const std::uint32_t seq = rig.driver.status().command_seq;
  EXPECT_FALSE(rig.driver.move(0.051, 0.1, 60));
  EXPECT_FALSE(rig.driver.move(0.02, 0.2, 60));
  EXPECT_FALSE(rig.driver.move(0.02, 0.1, 10));
  EXPECT_FALSE(rig.driver.move(0.02, 0.1, 190));
  EXPECT_EQ(rig.driver.status().command_seq, seq);
}

TEST(HandeDriver, MoveBeforeActivationFailsClearly) {
  Rig rig;
  rig.run_for(20);  // a status read: not activated
  EXPECT_EQ(rig.driver.status().state, GripperState::kInactive);
  ASSERT_TRUE(rig.driver.close(0.1, 60));
  EXPECT_EQ(rig.driver.status().command_result, GripperCommandResult::kFailed);
  EXPECT_EQ(rig.driver.status().error, GripperError::kNotActivated);
}

TEST(HandeDriver, MajorFaultStopsTheMoveAndReactivationClearsIt) {
  Rig rig;
  rig.activate();
  ASSERT_TRUE(rig.driver.close(0.05, 60));
  rig.run_for(100);
  rig.hande.inject_fault(g::kFaultOvercurrent);
  rig.run_command();
  auto s = rig.driver.status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kFailed);
  EXPECT_EQ(s.error, GripperError::kFault);
  EXPECT_EQ(s.state, GripperState::kFault);
  EXPECT_EQ(s.fault_gflt, g::kFaultOvercurrent);
  EXPECT_EQ(s.recovery, rt::GripperRecovery::kReactivate);
  // The documented recovery: a rising edge of rACT.
  rig.activate();
  s = rig.driver.status();
  EXPECT_EQ(s.fault_gflt, 0);
  EXPECT_EQ(s.state, GripperState::kReady);
  ASSERT_TRUE(rig.driver.close(0.15, 60));
  rig.run_command();
  EXPECT_EQ(rig.driver.status().command_result, GripperCommandResult::kDone);
}

TEST(HandeDriver, MinorFaultAsksToWait) {
  Rig rig;
  rig.activate();
  rig.hande.inject_fault(g::kFaultTemperature);
  rig.run_for(20);
  EXPECT_EQ(rig.driver.status().state, GripperState::kFault);
  EXPECT_EQ(rig.driver.status().recovery, rt::GripperRecovery::kWait);
  rig.hande.clear_fault();  // cooled down
  rig.run_for(20);
  EXPECT_EQ(rig.driver.status().state, GripperState::kReady);
}

TEST(HandeDriver, RetriesDroppedAnswersThenReportsNoAnswer) {
  Rig rig;
  rig.activate();
  rig.port.drop_next(2);  // within max_retries = 2
  ASSERT_TRUE(rig.driver.close(0.15, 60));
  rig.run_command();
  auto s = rig.driver.status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_EQ(s.timeouts, 2U);
  EXPECT_EQ(s.retries, 2U);

  rig.port.drop_next(3);  // one more than the retries
  ASSERT_TRUE(rig.driver.open(0.15, 60));
  rig.run_command();
  s = rig.driver.status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kFailed);
  EXPECT_EQ(s.error, GripperError::kNoAnswer);
  EXPECT_EQ(s.state, GripperState::kNoAnswer);
  EXPECT_EQ(s.timeouts, 5U);
  // The link comes back: the next status poll clears the state. The gripper did receive the
  // write whose answers were lost, so it is opening: a re-send of the same block is harmless.
  rig.run_for(30);
  EXPECT_EQ(rig.driver.status().state, GripperState::kMoving);
  rig.run_for(400);
  EXPECT_EQ(rig.driver.status().state, GripperState::kReady);
  EXPECT_NEAR(rig.driver.status().opening_m, 0.050, 1e-9);
}

TEST(HandeDriver, CorruptedAnswerIsCountedAndRetried) {
  Rig rig;
  rig.activate();
  rig.port.corrupt_next(1);
  ASSERT_TRUE(rig.driver.close(0.15, 60));
  rig.run_command();
  const auto& s = rig.driver.status();
  EXPECT_EQ(s.command_result, GripperCommandResult::kDone);
  EXPECT_EQ(s.crc_errors, 1U);
  EXPECT_EQ(s.retries, 1U);
  EXPECT_EQ(s.timeouts, 0U);
}

TEST(HandeDriver, ActivationTimesOut) {
  Rig rig(20'000 * kMs);  // a gripper whose activation never finishes in time
  rig.driver.activate();
  rig.run_command(3000);
  EXPECT_EQ(rig.driver.status().command_result, GripperCommandResult::kFailed);
  EXPECT_EQ(rig.driver.status().error, GripperError::kActivationTimeout);
  EXPECT_GE(rig.t, 1000 * kMs);
  EXPECT_LE(rig.t, 1100 * kMs);
}

TEST(HandeDriver, SameScenarioSameStatusSequence) {
  auto run = [] {
    Rig rig;
    rig.hande.set_object_width_m(0.021);
    std::uint64_t h = 1469598103934665603ULL;
    auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 1099511628211ULL; };
    rig.driver.activate();
    for (int i = 0; i < 2000; ++i) {
      if (i == 300) rig.driver.close(0.07, 80);
      if (i == 1200) rig.driver.open(0.15, 20);
      rig.tick();
      const auto& s = rig.driver.status();
      mix(static_cast<std::uint64_t>(s.stamp_ns));
      mix(static_cast<std::uint64_t>(s.opening_m * 1e9));
      mix(static_cast<std::uint64_t>(s.state));
      mix(static_cast<std::uint64_t>(s.object));
    }
    return h;
  };
  EXPECT_EQ(run(), run());
}

namespace {

// A port whose answers the test scripts.
class FakePort final : public rt::RegisterPort {
 public:
  bool try_start(const rt::RegisterRequest& r, std::int64_t) override {
    if (pending_) return false;
    pending_ = true;
    last = r;
    return true;
  }
  bool try_complete(rt::RegisterReply& reply, std::int64_t) override {
    if (!pending_ || stuck) return false;
    pending_ = false;
    reply = answer(last);
    return true;
  }
  bool busy() const override { return pending_; }
  std::function<rt::RegisterReply(const rt::RegisterRequest&)> answer;
  bool stuck = false;
  rt::RegisterRequest last;

 private:
  bool pending_ = false;
};

rt::RegisterReply status_reply(const g::HandeStatus& s) {
  rt::RegisterReply r;
  r.count = 3;
  const auto regs = g::encode_status(s);
  for (int i = 0; i < 3; ++i) r.values[i] = regs[i];
  return r;
}

}  // namespace

TEST(HandeDriver, WatchdogCatchesAStuckPort) {
  FakePort port;
  port.stuck = true;
  g::HandeDriver driver(port, driver_config());
  std::int64_t t = 0;
  for (; t <= 300 * kMs; t += kMs) driver.step(t);
  EXPECT_EQ(driver.status().state, GripperState::kNoAnswer);
  EXPECT_EQ(driver.status().timeouts, 1U);
  // When the port finally completes, its stale answer is dropped and polling resumes.
  g::HandeStatus s;
  s.sta = g::kStaActivated;
  port.answer = [&](const rt::RegisterRequest&) { return status_reply(s); };
  port.stuck = false;
  for (int i = 0; i < 30; ++i, t += kMs) driver.step(t);
  EXPECT_EQ(driver.status().state, GripperState::kReady);
}

TEST(HandeDriver, ExceptionFailsTheCommandWithoutRetry) {
  FakePort port;
  g::HandeStatus s;
  s.sta = g::kStaActivated;
  port.answer = [&](const rt::RegisterRequest& r) {
    if (r.op == rt::RegisterOp::kReadHolding) return status_reply(s);
    rt::RegisterReply e;
    e.status = rt::RegisterStatus::kException;
    e.exception_code = 2;
    return e;
  };
  g::HandeDriver driver(port, driver_config());
  std::int64_t t = 0;
  for (int i = 0; i < 5; ++i, t += kMs) driver.step(t);
  ASSERT_TRUE(driver.close(0.1, 60));
  for (int i = 0; i < 5; ++i, t += kMs) driver.step(t);
  EXPECT_EQ(driver.status().command_result, GripperCommandResult::kFailed);
  EXPECT_EQ(driver.status().error, GripperError::kException);
  EXPECT_EQ(driver.status().exceptions, 1U);
  EXPECT_EQ(driver.status().retries, 0U);
}

TEST(HandeDriver, MotionTimesOutWhenTheFingersNeverStop) {
  FakePort port;
  g::HandeStatus s;
  s.sta = g::kStaActivated;
  port.answer = [&](const rt::RegisterRequest& r) {
    if (r.op == rt::RegisterOp::kWriteMultiple) {
      const auto c = g::decode_command(std::span<const std::uint16_t, 3>(r.values.data(), 3));
      s.go_to_echo = c.go_to;
      s.position_echo = c.position;
      s.obj = 0;  // moving, forever
      return rt::RegisterReply{};
    }
    return status_reply(s);
  };
  auto cfg = driver_config();
  g::HandeDriver driver(port, cfg);
  std::int64_t t = 0;
  for (int i = 0; i < 5; ++i, t += kMs) driver.step(t);
  ASSERT_TRUE(driver.close(0.15, 60));
  const std::int64_t t0 = t;
  while (driver.busy() && t < 10'000 * kMs) driver.step(t += kMs);
  EXPECT_EQ(driver.status().error, GripperError::kMotionTimeout);
  // stroke / speed + margin = 333 ms + 500 ms.
  EXPECT_GE(t - t0, 833 * kMs);
  EXPECT_LE(t - t0, 850 * kMs);
}
