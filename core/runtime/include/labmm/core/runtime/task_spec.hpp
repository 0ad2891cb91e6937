#pragma once
// TaskSpec: one line of a task table, as data (ArduPilot's SCHED_TASK line, with the core and
// the overrun policy added). Columns:
//   id        dense index 0..n-1; the executive binds the task object by it
//   name      printed in stats and errors (a string literal: the table outlives no one)
//   period_us a whole number of base frames (the hyperperiod is their least common multiple)
//   budget_us worst-case execution time the analysis assumes; exceeding it is an overrun
//   priority  higher runs first within a frame; unique on its core
//   core      which executive (0 or 1 on the 2-core target) runs it
//   overrun   what the executive does after a release that overran (see OverrunPolicy)
#include <cstdint>
#include <string_view>

namespace labmm::core::runtime {

enum class OverrunPolicy : std::uint8_t {
  kCount,     // count it and carry on (the default: an overrun is a fault, not a reason to skip)
  kHoldSafe,  // count it and call the task's hold_safe() at once (wheels: command zero speed)
};

struct TaskSpec {
  std::uint16_t id = 0;
  std::string_view name;
  std::int64_t period_us = 0;
  std::int64_t budget_us = 0;
  int priority = 0;
  int core = 0;
  OverrunPolicy overrun = OverrunPolicy::kCount;
};

}  // namespace labmm::core::runtime
