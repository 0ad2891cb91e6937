#pragma once
// TaskTable: a validated task table and its schedulability analysis. Building one checks, and
// throws WiringError naming the offending task otherwise:
//   - ids dense (0..n-1) and unique, cores in range, at most kMaxTasksPerCore per core;
//   - periods positive multiples of the base frame (the architecture's "harmonic with the 2 ms
//     base frame": the reference table's 4 ms and 10 ms periods do not divide each other), with a
//     hyperperiod (their least common multiple) of at most 5000 frames;
//   - budgets positive; priorities unique per core and rate-monotonic (a faster task never has a
//     lower priority than a slower one on the same core);
//   - feasibility with deadline = period, from the exact response time of every task.
//
// The analysis. The executive is a non-preemptive frame loop: at frame f it runs the tasks due at
// f (f % period_frames == 0) in priority order, each to completion; a frame whose work spills past
// the next boundary delays the next frame (so a task can be blocked by lower-priority work of an
// earlier frame). With periods in whole frames and all tasks released together at frame 0, that
// schedule is periodic over the hyperperiod, so the worst response of each task is computed
// exactly by walking the frame table (with every job taking its budget) over hyperperiods until
// the backlog carried into a hyperperiod repeats. Because the loop is tick-driven, this is exact,
// not a bound: a virtual-time run whose tasks take exactly their budgets measures the same
// numbers (tests/unit/runtime check it). The classic non-preemptive RTA (blocking by the longest
// lower-priority task) is not a safe bound for a frame loop, which can be held up by several
// lower-priority jobs of an earlier frame; docs/runtime.md has the example.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "labmm/core/runtime/task_spec.hpp"

namespace labmm::core::runtime {

class TaskTable {
 public:
  static constexpr std::size_t kMaxTasksPerCore = 16;
  static constexpr int kMaxCores = 4;

  // Throws WiringError if the table is malformed or infeasible.
  TaskTable(std::span<const TaskSpec> tasks, std::int64_t base_frame_us, int cores);

  std::size_t size() const { return specs_.size(); }
  int cores() const { return cores_; }
  std::int64_t base_frame_ns() const { return base_frame_ns_; }
  const TaskSpec& spec(std::size_t id) const { return specs_[id]; }
  std::uint32_t period_frames(std::size_t id) const { return period_frames_[id]; }
  // Task ids of a core, highest priority first: the order a frame runs them in.
  std::span<const std::uint16_t> core_order(int core) const { return order_[static_cast<std::size_t>(core)]; }
  bool due(std::size_t id, std::uint64_t frame) const { return frame % period_frames_[id] == 0; }
  // Frames after which the schedule repeats (the least common multiple of the periods).
  std::uint64_t hyperperiod_frames() const { return hyperperiod_frames_; }
  // Worst response (nominal release to completion) of a task when every job takes its budget.
  std::int64_t analysed_response_ns(std::size_t id) const { return response_ns_[id]; }
  // Sum over the core's tasks of budget / period.
  double utilisation(int core) const { return utilisation_[static_cast<std::size_t>(core)]; }
  // Hyperperiods the analysis walked on the slowest-settling core before its backlog repeated: a
  // run this many hyperperiods long (plus one) reaches every worst case.
  int walked_hyperperiods() const { return walked_hyperperiods_; }

  // A human-readable table of the tasks, their analysis and utilisation (for logs and --help).
  std::string describe() const;

 private:
  void check_shape(std::span<const TaskSpec> tasks, std::int64_t base_frame_us, int cores);
  void analyse_core(int core);

  std::vector<TaskSpec> specs_;
  std::vector<std::uint32_t> period_frames_;
  std::vector<std::int64_t> response_ns_;
  std::vector<std::vector<std::uint16_t>> order_;
  std::vector<double> utilisation_;
  std::int64_t base_frame_ns_ = 0;
  std::uint64_t hyperperiod_frames_ = 1;
  int cores_ = 0;
  int walked_hyperperiods_ = 1;
};

}  // namespace labmm::core::runtime
