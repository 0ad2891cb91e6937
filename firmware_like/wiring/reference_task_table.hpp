#pragma once
// The reference task table (docs/ARCHITECTURE.md, "The executive"): seven tasks on two cores on a
// 2 ms base frame. Budgets are the design's allowances until each area measures its own task;
// the table is checked (and its analysis computed) when a TaskTable is built from it.
#include <span>

#include "labmm/core/runtime/task_spec.hpp"

namespace labmm::firmware {

inline constexpr std::int64_t kReferenceBaseFrameUs = 2000;
inline constexpr int kReferenceCores = 2;

// Task ids of the reference table (dense, as TaskTable requires).
enum ReferenceTaskId : std::uint16_t {
  kArmTask = 0,
  kCanRxTask,
  kWheelsTask,
  kGripperTask,
  kPerceptionTask,
  kPlanningTask,
  kMissionTask,
  kReferenceTaskCount,
};

std::span<const core::runtime::TaskSpec> reference_task_table();

}  // namespace labmm::firmware
