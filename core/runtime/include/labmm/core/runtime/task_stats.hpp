#pragma once
// TaskStats: what the executive accumulates for one task, in the cyclic path (no allocation:
// fixed histograms). snapshot() turns it into the published TaskStatsEntry.
#include <cstdint>

#include "labmm/core/runtime/log_histogram.hpp"
#include "labmm/core/runtime/messages/runtime_msgs.hpp"

namespace labmm::core::runtime {

class TaskStats {
 public:
  // One release: when its frame started (start_ns), when the task began and ended, against its
  // nominal release, budget and period.
  void record(std::int64_t nominal_ns, std::int64_t frame_start_ns, std::int64_t begin_ns,
              std::int64_t end_ns, std::int64_t budget_ns, std::int64_t period_ns) noexcept {
    const std::int64_t exec = end_ns - begin_ns;
    const std::int64_t response = end_ns - nominal_ns;
    const std::int64_t jitter = frame_start_ns - nominal_ns;
    ++runs_;
    last_overran_ = false;
    if (exec > budget_ns) {
      ++overruns_;
      last_overran_ = true;
    }
    if (response > period_ns) {
      ++deadline_misses_;
      last_overran_ = true;
    }
    if (exec > worst_exec_) worst_exec_ = exec;
    if (runs_ > 1 && begin_ns - last_begin_ > worst_gap_) worst_gap_ = begin_ns - last_begin_;
    last_begin_ = begin_ns;
    response_.add(response);
    jitter_.add(jitter);
  }

  // Did the last release exceed its budget or miss its deadline?
  bool last_overran() const noexcept { return last_overran_; }
  std::uint64_t runs() const noexcept { return runs_; }
  const LogHistogram& response() const noexcept { return response_; }
  const LogHistogram& release_jitter() const noexcept { return jitter_; }

  TaskStatsEntry snapshot(std::uint16_t id, std::int64_t analysed_ns) const noexcept {
    TaskStatsEntry e;
    e.id = id;
    e.runs = runs_;
    e.overruns = overruns_;
    e.deadline_misses = deadline_misses_;
    e.worst_response_ns = response_.max();
    e.p99_response_ns = response_.percentile(0.99);
    e.worst_exec_ns = worst_exec_;
    e.worst_release_jitter_ns = jitter_.max();
    e.p99_release_jitter_ns = jitter_.percentile(0.99);
    e.worst_start_gap_ns = worst_gap_;
    e.analysed_response_ns = analysed_ns;
    return e;
  }

 private:
  LogHistogram response_;
  LogHistogram jitter_;
  std::uint64_t runs_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t deadline_misses_ = 0;
  std::int64_t worst_exec_ = 0;
  std::int64_t worst_gap_ = 0;
  std::int64_t last_begin_ = 0;
  bool last_overran_ = false;
};

}  // namespace labmm::core::runtime
