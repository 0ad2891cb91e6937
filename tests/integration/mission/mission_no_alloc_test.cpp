// The mission's cyclic tasks do not allocate after init: the whole system runs on SimCell (base
// driving, arm moving to the observation posture, the book detected and followed), every task
// wrapped in a probe that counts global operator-new calls during its step() only. The device
// and mission tasks must show zero; perception (OpenCV inside detection and tracking) and
// planning (the motion planner's trees) are counted and printed, not bounded (docs/mission.md).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>

#include "labmm/core/runtime/virtual_executive.hpp"
#include "labmm/drivers/linux/monotonic_clock.hpp"
#include "labmm/drivers/sim/world/sim_cell.hpp"
#include "labmm/test/counting_allocator.hpp"
#include "wiring/mission_system.hpp"
#include "wiring/mission_task_table.hpp"

namespace rt = labmm::core::runtime;
namespace fw = labmm::firmware;
namespace world = labmm::drivers::sim::world;

namespace {

class CountingProbe final : public rt::CyclicTask {
 public:
  explicit CountingProbe(rt::CyclicTask& inner) : inner_(inner) {}
  void init() override { inner_.init(); }
  void step(const rt::Tick& tick) override {
    const std::int64_t before = labmm::test::allocation_count();
    inner_.step(tick);
    // The first release may size lazily grown buffers; after it, nothing.
    if (tick.run > 0) allocations += labmm::test::allocation_count() - before;
    ++steps;
  }
  void hold_safe(const rt::Tick& tick) override { inner_.hold_safe(tick); }
  std::int64_t allocations = 0;
  std::int64_t steps = 0;

 private:
  rt::CyclicTask& inner_;
};

}  // namespace

TEST(MissionNoAlloc, DeviceAndMissionTasksDoNotAllocateAfterInit) {
  world::Scenario sc = world::default_scenario();
  world::SimCell cell(sc, 1);
  labmm::drivers::linux::MonotonicClock wall;
  fw::MissionOptions mo;
  mo.workstation_x_m = -0.15;  // as `labmm sim` does: the base drives first
  mo.scene_base_x_m = -0.15;
  mo.observe_target_m = {sc.object.x_m + 0.15, sc.object.y_m, 0.33};
  fw::MissionSystem system(
      fw::MissionBackends{cell.base_can(), cell.base_config(), cell.ur_driver_streams(),
                          labmm::drivers::ur::UrDriverConfig{}, cell.gripper_port(), cell.camera(),
                          cell.camera_intrinsics(), cell.object_template_image(),
                          cell.object_width_m(), cell.object_height_m(), cell.flange_T_camera(),
                          cell.base_T_arm(), &wall},
      mo);
  const auto tasks = system.tasks_by_id();
  std::vector<std::unique_ptr<CountingProbe>> probes;
  std::vector<rt::CyclicTask*> bound;
  for (rt::CyclicTask* t : tasks) {
    probes.push_back(std::make_unique<CountingProbe>(*t));
    bound.push_back(probes.back().get());
  }
  rt::VirtualExecutive exec(system.table(), cell.clock());
  exec.bind_tasks(bound);
  exec.init_tasks();
  exec.run_frames(3500);  // 7 s: drive, observe, detect, follow
  EXPECT_NE(system.state(), "navigate");
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const auto& p = *probes[i];
    std::fprintf(stderr, "%-10.*s %7lld steps %6lld allocations\n",
                 static_cast<int>(system.table().spec(i).name.size()),
                 system.table().spec(i).name.data(), static_cast<long long>(p.steps),
                 static_cast<long long>(p.allocations));
    EXPECT_GT(p.steps, 0);
    if (i != fw::kMissionPerceptionTask && i != fw::kMissionPlanningTask) {
      EXPECT_EQ(p.allocations, 0) << system.table().spec(i).name;
    }
  }
}
