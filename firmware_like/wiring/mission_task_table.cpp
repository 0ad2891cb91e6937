#include "wiring/mission_task_table.hpp"

#include <array>

namespace labmm::firmware {
namespace {
using core::runtime::OverrunPolicy;
using core::runtime::TaskSpec;

// id, name, period_us, budget_us, priority (higher first, per core), core, overrun policy.
// The navigator runs just before the wheels task in the same frame, so the command it publishes
// is visible to the wheels at its next release (LET: 20 ms, inside the controller's 60 ms
// command timeout).
constexpr std::array<TaskSpec, kMissionTaskCount> kTable = {{
    {kMissionArmTask, "arm", 2000, 600, 50, 0, OverrunPolicy::kCount},
    {kMissionCanRxTask, "can_rx", 4000, 200, 40, 0, OverrunPolicy::kCount},
    {kMissionNavigatorTask, "navigator", 20000, 100, 35, 0, OverrunPolicy::kCount},
    {kMissionWheelsTask, "wheels", 20000, 300, 30, 0, OverrunPolicy::kHoldSafe},
    {kMissionGripperTask, "gripper", 100000, 300, 20, 0, OverrunPolicy::kCount},
    {kMissionPerceptionTask, "perception", 10000, 6000, 50, 1, OverrunPolicy::kCount},
    {kMissionPlanningTask, "planning", 20000, 5000, 40, 1, OverrunPolicy::kCount},
    {kMissionMissionTask, "mission", 100000, 1000, 30, 1, OverrunPolicy::kCount},
}};
}  // namespace

std::span<const TaskSpec> mission_task_table() {
  return kTable;
}

}  // namespace labmm::firmware
