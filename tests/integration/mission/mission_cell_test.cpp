// The whole mission in the executive, on a cell composed of main's simulated devices (test_cell):
// the base drives to the workstation, the arm observes, detects and follows the sliding book,
// grasps it once still, lifts it and holds it. Virtual time, one thread, deterministic.
#include <gtest/gtest.h>

#include <cstdio>

#include "labmm/core/runtime/virtual_executive.hpp"
#include "labmm/test/test_options.hpp"
#include "test_cell.hpp"
#include "wiring/mission_system.hpp"

namespace {

using labmm::firmware::MissionOptions;
using labmm::firmware::MissionSystem;
using labmm::test::TestCell;

struct MissionRun {
  std::string outcome;
  std::string hash;
  double lift_m = 0.0;
  double sim_s = 0.0;
};

MissionRun run_mission(const labmm::test::TestCellScript& script, double max_s, bool print) {
  TestCell cell(script);
  MissionOptions options;
  MissionSystem system(cell.backends(), options);
  labmm::core::runtime::VirtualExecutive exec(system.table(), cell.clock());
  exec.bind_tasks(system.tasks_by_id());
  exec.init_tasks();
  const auto frames = static_cast<std::uint64_t>(max_s / 0.002);
  std::uint64_t f = 0;
  double held_lift = 0.0;
  for (; f < frames && !system.finished(); f += 50) {
    exec.run_frames(50);
    held_lift = std::max(held_lift, cell.held() ? cell.lift_m() : 0.0);
  }
  if (print) {
    for (const auto& e : system.events(exec.origin_ns())) {
      std::fprintf(stderr, "  %7.2f s  %-16.*s %.*s\n", e.t_s, static_cast<int>(e.state.size()),
                   e.state.data(), static_cast<int>(e.reason.size()), e.reason.data());
    }
  }
  return {std::string(system.outcome()), system.hash_hex(), held_lift,
          static_cast<double>(f) * 0.002};
}

}  // namespace

TEST(MissionCell, DrivesDetectsFollowsGraspsLiftsAndHolds) {
  labmm::test::TestCellScript script;
  const MissionRun r = run_mission(script, 40.0, true);
  std::fprintf(stderr, "outcome %s after %.1f s, lift %.3f m, hash %s\n", r.outcome.c_str(),
               r.sim_s, r.lift_m, r.hash.c_str());
  EXPECT_EQ(r.outcome, "success");
  EXPECT_GE(r.lift_m, 0.05);
  EXPECT_EQ(r.hash.size(), 16U);
}
