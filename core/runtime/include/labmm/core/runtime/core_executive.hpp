#pragma once
// CoreExecutive: the frame loop body of one core, shared by both run modes. The caller decides
// when a frame starts (the wall-clock thread after clock_nanosleep, the virtual runner after a
// jump in virtual time) and calls run_frame(); run_frame() runs the tasks due at that frame in
// priority order, each to completion, and accounts their statistics against the clock it is
// given. Which tasks run, and in which order, depends only on the frame number.
//
// Every stats_every_frames frames it publishes an ExecStatsMsg on stats_topic() (LET-stamped like
// any task output). Nothing here allocates after construction.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/hal/clock.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/messages/runtime_msgs.hpp"
#include "labmm/core/runtime/task_stats.hpp"
#include "labmm/core/runtime/task_table.hpp"

namespace labmm::core::runtime {

using ExecStatsTopic = Latest<ExecStatsMsg, 2>;

class CoreExecutive {
 public:
  // tasks_by_id[i] runs TaskSpec id i; every task of this core must be bound (non-null), or
  // WiringError names the one that is not. The table must outlive the executive.
  CoreExecutive(const TaskTable& table, int core, std::span<CyclicTask* const> tasks_by_id,
                std::uint64_t stats_every_frames = 50);

  int core() const { return core_; }
  const TaskTable& table() const { return *table_; }

  // Calls init() of this core's tasks, in priority order.
  void init_tasks();

  // Runs frame `frame`, whose nominal start is origin_ns + frame * base frame; `clock` says when
  // things happen (now_ns() is read around each task).
  void run_frame(std::uint64_t frame, std::int64_t origin_ns, Clock& clock);

  // Frames run so far.
  std::uint64_t frames_run() const { return frames_run_; }
  const TaskStats& stats(std::size_t id) const { return stats_[id]; }
  // The current statistics of this core's tasks, as published.
  ExecStatsMsg stats_message(std::uint64_t frame, std::int64_t stamp_ns) const;
  const ExecStatsTopic& stats_topic() const { return *stats_topic_; }

 private:
  const TaskTable* table_;
  int core_;
  std::vector<CyclicTask*> tasks_;
  std::vector<TaskStats> stats_;  // indexed by task id (only this core's are used)
  std::unique_ptr<ExecStatsTopic> stats_topic_;
  std::uint64_t stats_every_frames_;
  std::uint64_t frames_run_ = 0;
};

}  // namespace labmm::core::runtime
