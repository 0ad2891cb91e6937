#include "labmm/core/runtime/core_executive.hpp"

#include <string>

#include "labmm/core/runtime/wiring_error.hpp"

namespace labmm::core::runtime {
namespace {
// Writer names must outlive the topic; one per possible core.
constexpr const char* kStatsWriter[TaskTable::kMaxCores] = {"executive/core0", "executive/core1",
                                                             "executive/core2", "executive/core3"};
constexpr const char* kStatsTopic[TaskTable::kMaxCores] = {"exec_stats/core0", "exec_stats/core1",
                                                            "exec_stats/core2", "exec_stats/core3"};
}  // namespace

CoreExecutive::CoreExecutive(const TaskTable& table, int core,
                             std::span<CyclicTask* const> tasks_by_id,
                             std::uint64_t stats_every_frames)
    : table_(&table),
      core_(core),
      tasks_(tasks_by_id.begin(), tasks_by_id.end()),
      stats_(table.size()),
      stats_every_frames_(stats_every_frames == 0 ? 1 : stats_every_frames) {
  if (core < 0 || core >= table.cores()) {
    throw WiringError("executive: core " + std::to_string(core) + " is not in the task table");
  }
  if (tasks_.size() != table.size()) {
    throw WiringError("executive: " + std::to_string(tasks_.size()) + " task objects for a table of " +
                      std::to_string(table.size()));
  }
  for (std::uint16_t id : table.core_order(core)) {
    if (tasks_[id] == nullptr) {
      throw WiringError("executive: task '" + std::string(table.spec(id).name) + "' (id " +
                        std::to_string(id) + ") has no task object bound");
    }
  }
  stats_topic_ = std::make_unique<ExecStatsTopic>(kStatsTopic[core]);
  stats_topic_->claim_writer(kStatsWriter[core]);
}

void CoreExecutive::init_tasks() {
  for (std::uint16_t id : table_->core_order(core_)) tasks_[id]->init();
}

void CoreExecutive::run_frame(std::uint64_t frame, std::int64_t origin_ns, Clock& clock) {
  const std::int64_t base_ns = table_->base_frame_ns();
  const std::int64_t nominal = origin_ns + static_cast<std::int64_t>(frame) * base_ns;
  const std::int64_t frame_start = clock.now_ns();
  for (std::uint16_t id : table_->core_order(core_)) {
    if (!table_->due(id, frame)) continue;
    const TaskSpec& spec = table_->spec(id);
    TaskStats& st = stats_[id];
    Tick tick;
    tick.frame = frame;
    tick.release_ns = nominal;
    tick.period_frames = table_->period_frames(id);
    tick.period_ns = static_cast<std::int64_t>(tick.period_frames) * base_ns;
    tick.run = st.runs();
    const std::int64_t begin = clock.now_ns();
    tasks_[id]->step(tick);
    const std::int64_t end = clock.now_ns();
    st.record(nominal, frame_start, begin, end, spec.budget_us * 1000, tick.period_ns);
    if (st.last_overran() && spec.overrun == OverrunPolicy::kHoldSafe) tasks_[id]->hold_safe(tick);
  }
  ++frames_run_;
  if ((frame + 1) % stats_every_frames_ == 0) {
    // Visible from the next frame, like any task output.
    stats_topic_->publish(stats_message(frame, nominal), frame + 1);
  }
}

ExecStatsMsg CoreExecutive::stats_message(std::uint64_t frame, std::int64_t stamp_ns) const {
  ExecStatsMsg m;
  m.stamp_ns = stamp_ns;
  m.frame = frame;
  m.core = static_cast<std::uint8_t>(core_);
  for (std::uint16_t id : table_->core_order(core_)) {
    m.tasks[m.task_count++] = stats_[id].snapshot(id, table_->analysed_response_ns(id));
  }
  return m;
}

}  // namespace labmm::core::runtime
