#include "wiring/reference_task_table.hpp"

#include <array>

namespace labmm::firmware {
namespace {
using core::runtime::OverrunPolicy;
using core::runtime::TaskSpec;

// id, name, period_us, budget_us, priority (higher first, per core), core, overrun policy.
// Core 0 holds the device loops, core 1 the heavy computation, so a long perception or planning
// slice never delays the arm's 2 ms setpoint. Core 0's frame work (arm + CAN) fits in one frame;
// core 1 spills over frames by design, and the analysis bounds it.
constexpr std::array<TaskSpec, kReferenceTaskCount> kTable = {{
    {kArmTask, "arm", 2000, 600, 50, 0, OverrunPolicy::kCount},            // UR driver + IK, 500 Hz
    {kCanRxTask, "can_rx", 4000, 200, 40, 0, OverrunPolicy::kCount},       // CAN feedback, 250 Hz
    {kWheelsTask, "wheels", 20000, 300, 30, 0, OverrunPolicy::kHoldSafe},  // base control, 50 Hz
    {kGripperTask, "gripper", 100000, 300, 20, 0, OverrunPolicy::kCount},  // Hand-E, 10 Hz
    {kPerceptionTask, "perception", 10000, 6000, 50, 1, OverrunPolicy::kCount},  // 100 Hz
    {kPlanningTask, "planning", 20000, 5000, 40, 1, OverrunPolicy::kCount},      // slices, 50 Hz
    {kMissionTask, "mission", 100000, 1000, 30, 1, OverrunPolicy::kCount},       // 10 Hz
}};
}  // namespace

std::span<const TaskSpec> reference_task_table() {
  return kTable;
}

}  // namespace labmm::firmware
