#pragma once
// The mission's task table: the reference table (reference_task_table.hpp) plus the navigator,
// eight tasks on two cores on a 2 ms base frame. Core 0 runs the device loops (arm driver + IK at
// 500 Hz, CAN, navigator and wheels at 50 Hz, gripper at 10 Hz), core 1 the computation
// (perception at 100 Hz — work only on a new 30 Hz frame — planning slices at 50 Hz, mission at
// 10 Hz), so no perception or planning slice ever delays the arm's setpoint.
//
// Each row binds its task object (as ArduPilot's scheduler table binds the object in the row),
// so the ids, the schedule and the objects are one list: mission_task_rows() takes the tasks
// and returns the rows, from which MissionSystem builds the TaskTable and the executive's
// binding. The topics each task reads and writes are in mission_topic_table.hpp.
#include <array>
#include <cstdint>
#include <span>

#include "labmm/core/runtime/cyclic_task.hpp"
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

// The task objects, by role (MissionSystem owns them).
struct MissionTaskObjects {
  core::runtime::CyclicTask* arm = nullptr;
  core::runtime::CyclicTask* can_rx = nullptr;
  core::runtime::CyclicTask* navigator = nullptr;
  core::runtime::CyclicTask* wheels = nullptr;
  core::runtime::CyclicTask* gripper = nullptr;
  core::runtime::CyclicTask* perception = nullptr;
  core::runtime::CyclicTask* planning = nullptr;
  core::runtime::CyclicTask* mission = nullptr;
};

// One row: the schedule and the object it runs.
struct MissionTaskRow {
  core::runtime::TaskSpec spec;
  core::runtime::CyclicTask* task = nullptr;
};

using MissionTaskRows = std::array<MissionTaskRow, kMissionTaskCount>;

// The rows with `tasks` bound (null members stay unbound: the executive refuses them by name).
MissionTaskRows mission_task_rows(const MissionTaskObjects& tasks);

// The schedule alone (ids, periods, budgets, priorities, cores, policies), for analysis.
std::span<const core::runtime::TaskSpec> mission_task_table();

}  // namespace labmm::firmware
