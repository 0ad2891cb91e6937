#pragma once
// The executive's per-task statistics by task name (runs, overruns, deadline misses, worst and
// p99 response, against the table's analysis), as `labmm run` and `labmm sim --json` report
// them: a JSON array, one object per task in id order, and one stderr line per task. Read after
// the executive stopped (or between virtual-time steps), never from a cyclic task.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "labmm/core/runtime/core_executive.hpp"
#include "labmm/core/runtime/task_table.hpp"

namespace labmm::firmware {

// cores[c] is the executive of table core c.
nlohmann::json core_task_stats_json(const core::runtime::TaskTable& table,
                                    std::span<const core::runtime::CoreExecutive* const> cores);

// Any executive with core(c) (VirtualExecutive, WallClockExecutive).
template <typename Executive>
nlohmann::json task_stats_json(const core::runtime::TaskTable& table, const Executive& exec) {
  std::vector<const core::runtime::CoreExecutive*> cores;
  for (int c = 0; c < table.cores(); ++c) cores.push_back(&exec.core(c));
  return core_task_stats_json(table, cores);
}

// "<prefix>: task arm (core 0): 5000 runs, 0 overruns, 0 deadline misses, worst 0.61 ms, p99
// 0.60 ms (analysed 0.80 ms)" per task.
void print_task_stats(std::FILE* out, const char* prefix, const nlohmann::json& tasks);

}  // namespace labmm::firmware
