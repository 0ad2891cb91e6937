// Faults reach the mission in the simulation (SimCell + MissionSystem + VirtualExecutive, through
// `labmm sim`'s trial runner): the simulated drives' bus-off and a silent drive, the operator's
// e-stop, and the emulated controller's program stop each end the mission held, with the fault
// as its outcome and reason (named values), instead of the mission driving on. Each case is
// about 2 s simulated.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>

#include "labmm/drivers/sim/world/sim_cell.hpp"
#include "mission/sim_trial.hpp"
#include "wiring/mission_system.hpp"

namespace ms = labmm::firmware::mission;
namespace world = labmm::drivers::sim::world;
using labmm::firmware::MissionSystem;

namespace {

constexpr double kFaultAtS = 1.0;  // while the base drives to the workstation (it arrives at 1.4 s)

struct Result {
  nlohmann::json doc;
  std::string state_at_fault;
};

Result run_with(const std::function<void(world::SimCell&, MissionSystem&)>& inject) {
  ms::SimTrialOptions o;
  o.duration_s = 4.0;
  Result r;
  bool done = false;
  o.each_frame = [&](double t_s, world::SimCell& cell, MissionSystem& system) {
    if (!done && t_s >= kFaultAtS) {
      r.state_at_fault = std::string(system.state());
      inject(cell, system);
      done = true;
    }
  };
  bool bad = false;
  r.doc = ms::run_sim_trial(o, bad, stderr);
  return r;
}

std::string last_reason(const nlohmann::json& doc) {
  return doc["events"].empty() ? "" : doc["events"].back()["reason"].get<std::string>();
}

void expect_ended(const Result& r, const char* outcome, const char* reason) {
  EXPECT_EQ(r.state_at_fault, "navigate");  // the fault came while the mission was running
  EXPECT_EQ(r.doc["outcome"], outcome);
  EXPECT_EQ(last_reason(r.doc), reason);
  // Held at once: it ended within a second of the fault, not at the trial's 4 s.
  const double t_end = r.doc["events"].back()["t_s"].get<double>();
  EXPECT_GT(t_end, kFaultAtS);
  EXPECT_LT(t_end, kFaultAtS + 1.0);
}

}  // namespace

TEST(MissionFault, BaseBusOffEndsTheMissionAsABaseFault) {
  const Result r = run_with([](world::SimCell& cell, MissionSystem&) {
    cell.puma_bus().inject_bus_off(cell.clock().now_ns(), 200'000'000);
  });
  expect_ended(r, "base_fault", "base_bus_off");
}

TEST(MissionFault, ASilentDriveEndsTheMissionAsStaleFeedback) {
  const Result r =
      run_with([](world::SimCell& cell, MissionSystem&) { cell.puma_bus().set_silent(2, true); });
  expect_ended(r, "base_fault", "base_stale_feedback");
}

TEST(MissionFault, TheOperatorsEstopReachesTheBaseAndEndsTheMission) {
  const Result r =
      run_with([](world::SimCell&, MissionSystem& system) { system.set_base_estop(true); });
  expect_ended(r, "base_fault", "base_estop");
}

TEST(MissionFault, TheControllersProgramStopEndsTheMissionAsAnArmFault) {
  const Result r = run_with(
      [](world::SimCell& cell, MissionSystem&) { cell.ur_emulator().on_dashboard("stop"); });
  expect_ended(r, "arm_fault", "arm_program_stopped");
}

TEST(MissionFault, NoFaultNoFaultOutcome) {
  // The same trial without an injection is still running at 2.5 s (navigating or searching).
  ms::SimTrialOptions o;
  o.duration_s = 2.5;
  bool bad = false;
  const nlohmann::json doc = ms::run_sim_trial(o, bad, nullptr);
  EXPECT_EQ(doc["outcome"], "timeout");
  ASSERT_TRUE(doc["tasks"].is_array());
  ASSERT_EQ(doc["tasks"].size(), 8U);
  EXPECT_EQ(doc["tasks"][0]["name"], "arm");
  EXPECT_EQ(doc["tasks"][0]["runs"], 1250);  // 2.5 s at 500 Hz
  EXPECT_EQ(doc["tasks"][7]["name"], "mission");
  EXPECT_EQ(doc["tasks"][7]["overruns"], 0);
}
