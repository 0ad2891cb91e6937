#pragma once
// Messages of the runtime itself: the executive's per-task statistics, published on each core's
// stats topic (CoreExecutive::stats_topic()) every stats period and read by whoever reports them.
#include <array>
#include <cstdint>

namespace labmm::core::runtime {

struct TaskStatsEntry {
  std::uint16_t id = 0;  // TaskSpec::id; the name is in the task table
  std::uint64_t runs = 0;
  std::uint64_t overruns = 0;         // releases whose execution exceeded budget_us
  std::uint64_t deadline_misses = 0;  // releases whose response exceeded the period
  std::int64_t worst_response_ns = 0;  // release (nominal) to completion
  std::int64_t p99_response_ns = 0;
  std::int64_t worst_exec_ns = 0;
  std::int64_t worst_release_jitter_ns = 0;  // frame start minus nominal release
  std::int64_t p99_release_jitter_ns = 0;
  std::int64_t worst_start_gap_ns = 0;  // longest time between two consecutive starts
  std::int64_t analysed_response_ns = 0;  // what the table's analysis predicted
};

struct ExecStatsMsg {
  static constexpr std::size_t kMaxTasks = 16;
  std::int64_t stamp_ns = 0;  // nominal time of the frame after which it was published
  std::uint64_t frame = 0;
  std::uint8_t core = 0;
  std::uint8_t task_count = 0;
  std::array<TaskStatsEntry, kMaxTasks> tasks{};
};

}  // namespace labmm::core::runtime
