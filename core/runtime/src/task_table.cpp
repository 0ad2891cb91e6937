#include "labmm/core/runtime/task_table.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "labmm/core/runtime/wiring_error.hpp"

namespace labmm::core::runtime {
namespace {

std::string task_label(const TaskSpec& t) {
  return "task '" + std::string(t.name) + "' (id " + std::to_string(t.id) + ", core " +
         std::to_string(t.core) + ")";
}

std::string ms(std::int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f ms", static_cast<double>(ns) / 1e6);
  return buf;
}

// Hyperperiods walked before the analysis gives up on the backlog settling (it settles after one
// or two when the core is not overloaded; a growing backlog means utilisation > 1).
constexpr int kMaxHyperperiods = 64;
// Keeps the analysis (and a test run over a hyperperiod) short: 10 s of 2 ms frames.
constexpr std::uint64_t kMaxHyperperiodFrames = 5000;

}  // namespace

TaskTable::TaskTable(std::span<const TaskSpec> tasks, std::int64_t base_frame_us, int cores) {
  check_shape(tasks, base_frame_us, cores);
  for (int c = 0; c < cores_; ++c) analyse_core(c);
  for (const TaskSpec& t : specs_) {
    const std::int64_t period_ns = t.period_us * 1000;
    if (response_ns_[t.id] > period_ns) {
      throw WiringError("infeasible task table: " + task_label(t) + " has worst response " +
                        ms(response_ns_[t.id]) + ", over its period (deadline) " + ms(period_ns) +
                        "; core " + std::to_string(t.core) + " utilisation " +
                        std::to_string(utilisation(t.core)));
    }
  }
}

void TaskTable::check_shape(std::span<const TaskSpec> tasks, std::int64_t base_frame_us, int cores) {
  if (base_frame_us <= 0) throw WiringError("task table: base frame must be positive");
  if (cores < 1 || cores > kMaxCores) {
    throw WiringError("task table: core count " + std::to_string(cores) + " not in 1.." +
                      std::to_string(kMaxCores));
  }
  if (tasks.empty()) throw WiringError("task table: no tasks");
  cores_ = cores;
  base_frame_ns_ = base_frame_us * 1000;
  specs_.assign(tasks.size(), TaskSpec{});
  std::vector<bool> seen(tasks.size(), false);
  for (const TaskSpec& t : tasks) {
    if (t.id >= tasks.size() || seen[t.id]) {
      throw WiringError("task table: " + task_label(t) + ": ids must be unique and dense 0.." +
                        std::to_string(tasks.size() - 1));
    }
    seen[t.id] = true;
    specs_[t.id] = t;
  }
  period_frames_.assign(specs_.size(), 1);
  response_ns_.assign(specs_.size(), 0);
  order_.assign(static_cast<std::size_t>(cores_), {});
  utilisation_.assign(static_cast<std::size_t>(cores_), 0.0);
  for (const TaskSpec& t : specs_) {
    if (t.core < 0 || t.core >= cores_) {
      throw WiringError("task table: " + task_label(t) + ": core out of range 0.." +
                        std::to_string(cores_ - 1));
    }
    if (t.period_us <= 0 || t.period_us % base_frame_us != 0) {
      throw WiringError("task table: " + task_label(t) + ": period " + std::to_string(t.period_us) +
                        " us is not a positive multiple of the " + std::to_string(base_frame_us) +
                        " us base frame");
    }
    if (t.budget_us <= 0) throw WiringError("task table: " + task_label(t) + ": budget must be positive");
    period_frames_[t.id] = static_cast<std::uint32_t>(t.period_us / base_frame_us);
    order_[static_cast<std::size_t>(t.core)].push_back(t.id);
    utilisation_[static_cast<std::size_t>(t.core)] +=
        static_cast<double>(t.budget_us) / static_cast<double>(t.period_us);
  }
  // Periods are whole base frames ("harmonic with the base frame": 500, 250, 100, 50 and 10 Hz on
  // 2 ms); the schedule repeats after the least common multiple of them.
  for (const TaskSpec& t : specs_) {
    hyperperiod_frames_ = std::lcm(hyperperiod_frames_, std::uint64_t{period_frames_[t.id]});
    if (hyperperiod_frames_ > kMaxHyperperiodFrames) {
      throw WiringError("task table: " + task_label(t) + ": the periods' least common multiple exceeds " +
                        std::to_string(kMaxHyperperiodFrames) + " base frames; choose periods that divide one another");
    }
  }
  for (auto& ids : order_) {
    if (ids.size() > kMaxTasksPerCore) {
      throw WiringError("task table: more than " + std::to_string(kMaxTasksPerCore) +
                        " tasks on one core");
    }
    std::sort(ids.begin(), ids.end(), [this](std::uint16_t x, std::uint16_t y) {
      return specs_[x].priority > specs_[y].priority;
    });
    for (std::size_t i = 1; i < ids.size(); ++i) {
      const TaskSpec& hi = specs_[ids[i - 1]];
      const TaskSpec& lo = specs_[ids[i]];
      if (hi.priority == lo.priority) {
        throw WiringError("task table: " + task_label(hi) + " and " + task_label(lo) +
                          " share priority " + std::to_string(hi.priority));
      }
      if (hi.period_us > lo.period_us) {
        throw WiringError("task table: priorities not rate-monotonic: " + task_label(lo) +
                          " (period " + std::to_string(lo.period_us) + " us) is below " +
                          task_label(hi) + " (period " + std::to_string(hi.period_us) + " us)");
      }
    }
  }
}

void TaskTable::analyse_core(int core) {
  const auto& ids = order_[static_cast<std::size_t>(core)];
  if (ids.empty()) return;
  const auto frames = static_cast<std::int64_t>(hyperperiod_frames_);
  const std::int64_t hyper_ns = frames * base_frame_ns_;
  std::int64_t busy_until = 0;  // when the core finishes the work released so far
  std::int64_t carried = -1;    // backlog carried into the current hyperperiod
  for (int h = 0; h < kMaxHyperperiods; ++h) {
    const std::int64_t origin = h * hyper_ns;
    const std::int64_t backlog = std::max<std::int64_t>(0, busy_until - origin);
    if (backlog == carried) {  // the walk from here repeats the previous hyperperiod
      walked_hyperperiods_ = std::max(walked_hyperperiods_, h);
      return;
    }
    carried = backlog;
    for (std::int64_t f = 0; f < frames; ++f) {
      const std::int64_t release = origin + f * base_frame_ns_;
      std::int64_t t = std::max(release, busy_until);
      for (std::uint16_t id : ids) {
        if (f % period_frames_[id] != 0) continue;
        t += specs_[id].budget_us * 1000;
        response_ns_[id] = std::max(response_ns_[id], t - release);
      }
      busy_until = t;
    }
  }
  // The backlog kept growing: more work than time. Name the lowest-priority task, which suffers.
  const TaskSpec& last = specs_[ids.back()];
  throw WiringError("infeasible task table: core " + std::to_string(core) + " is overloaded (utilisation " +
                    std::to_string(utilisation(core)) + "); " + task_label(last) +
                    " reaches a response of " + ms(response_ns_[last.id]) + " and growing");
}

std::string TaskTable::describe() const {
  std::string out;
  char line[200];
  std::snprintf(line, sizeof line, "task table: base frame %.3f ms, hyperperiod %llu frames\n",
                static_cast<double>(base_frame_ns_) / 1e6,
                static_cast<unsigned long long>(hyperperiod_frames_));
  out += line;
  std::snprintf(line, sizeof line, "  %-3s %-16s %4s %9s %9s %5s %11s %9s\n", "id", "name", "core",
                "period_ms", "budget_ms", "prio", "worst_R_ms", "policy");
  out += line;
  for (int c = 0; c < cores_; ++c) {
    for (std::uint16_t id : order_[static_cast<std::size_t>(c)]) {
      const TaskSpec& t = specs_[id];
      std::snprintf(line, sizeof line, "  %-3u %-16.*s %4d %9.3f %9.3f %5d %11.3f %9s\n", id,
                    static_cast<int>(t.name.size()), t.name.data(), t.core,
                    static_cast<double>(t.period_us) / 1e3, static_cast<double>(t.budget_us) / 1e3,
                    t.priority, static_cast<double>(response_ns_[id]) / 1e6,
                    t.overrun == OverrunPolicy::kHoldSafe ? "hold-safe" : "count");
      out += line;
    }
    std::snprintf(line, sizeof line, "  core %d utilisation %.3f\n", c, utilisation(c));
    out += line;
  }
  return out;
}

}  // namespace labmm::core::runtime
