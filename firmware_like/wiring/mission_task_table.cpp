#include "wiring/mission_task_table.hpp"

namespace labmm::firmware {
namespace {
using core::runtime::OverrunPolicy;
using core::runtime::TaskSpec;
}  // namespace

// id, name, period_us, budget_us, priority (higher first, per core), core, overrun policy; the
// object.
// The navigator runs just before the wheels task in the same frame, so the command it publishes
// is visible to the wheels at its next release (LET: 20 ms, inside the controller's 60 ms
// command timeout).
MissionTaskRows mission_task_rows(const MissionTaskObjects& t) {
  return {{
      {{kMissionArmTask, "arm", 2000, 600, 50, 0, OverrunPolicy::kCount}, t.arm},
      {{kMissionCanRxTask, "can_rx", 4000, 200, 40, 0, OverrunPolicy::kCount}, t.can_rx},
      {{kMissionNavigatorTask, "navigator", 20000, 100, 35, 0, OverrunPolicy::kCount}, t.navigator},
      {{kMissionWheelsTask, "wheels", 20000, 300, 30, 0, OverrunPolicy::kHoldSafe}, t.wheels},
      {{kMissionGripperTask, "gripper", 100000, 300, 20, 0, OverrunPolicy::kCount}, t.gripper},
      {{kMissionPerceptionTask, "perception", 10000, 6000, 50, 1, OverrunPolicy::kCount},
       t.perception},
      {{kMissionPlanningTask, "planning", 20000, 5000, 40, 1, OverrunPolicy::kCount}, t.planning},
      {{kMissionMissionTask, "mission", 100000, 1000, 30, 1, OverrunPolicy::kCount}, t.mission},
  }};
}

std::span<const TaskSpec> mission_task_table() {
  static const std::array<TaskSpec, kMissionTaskCount> specs = [] {
    std::array<TaskSpec, kMissionTaskCount> s{};
    const MissionTaskRows rows = mission_task_rows({});
    for (std::size_t i = 0; i < rows.size(); ++i) s[i] = rows[i].spec;
    return s;
  }();
  return specs;
}

}  // namespace labmm::firmware
