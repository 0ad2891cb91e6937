#pragma once
// The mission's task table: the reference table (reference_task_table.hpp) plus the navigator,
// eight tasks on two cores on a 2 ms base frame. Core 0 runs the device loops (arm driver + IK at
// 500 Hz, CAN, navigator and wheels at 50 Hz, gripper at 10 Hz), core 1 the computation
// (perception at 100 Hz — work only on a new 30 Hz frame — planning slices at 50 Hz, mission at
// 10 Hz), so no perception or planning slice ever delays the arm's setpoint.
#include <cstdint>
#include <span>

#include "labmm/core/runtime/task_spec.hpp"

namespace labmm::firmware {

inline constexpr std::int64_t kMissionBaseFrameUs = 2000;
inline constexpr int kMissionCores = 2;

enum MissionTaskId : std::uint16_t {
  kMissionArmTask = 0,
  kMissionCanRxTask,
  kMissionNavigatorTask,
  kMissionWheelsTask,
  kMissionGripperTask,
  kMissionPerceptionTask,
  kMissionPlanningTask,
  kMissionMissionTask,
  kMissionTaskCount,
};

std::span<const core::runtime::TaskSpec> mission_task_table();

}  // namespace labmm::firmware
