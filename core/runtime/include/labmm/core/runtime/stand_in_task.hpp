#pragma once
// StandInTask: a placeholder for a task of the reference table whose real implementation has not
// landed yet. Each release it consumes a fixed CPU time (a fraction of its budget) through a
// Workload, optionally an injected extra on chosen releases (to exercise the overrun policy), and
// publishes a heartbeat on a Latest topic so the data path is exercised too.
#include <cstdint>

#include "labmm/core/runtime/cyclic_task.hpp"
#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/latest_writer.hpp"
#include "labmm/core/runtime/workload.hpp"

namespace labmm::core::runtime {

struct HeartbeatMsg {
  std::uint64_t frame = 0;
  std::uint64_t run = 0;
  std::int64_t release_ns = 0;
};

using HeartbeatTopic = Latest<HeartbeatMsg, 4>;

class StandInTask final : public CyclicTask {
 public:
  StandInTask(const char* name, Workload& workload, std::int64_t cost_ns, HeartbeatTopic& heartbeat)
      : workload_(&workload), cost_ns_(cost_ns), heartbeat_(heartbeat, name) {}

  // Every `every` releases (0: never), add extra_ns to the cost: an injected overrun.
  void inject_overrun(std::uint64_t every, std::int64_t extra_ns) {
    inject_every_ = every;
    extra_ns_ = extra_ns;
  }

  void step(const Tick& tick) override {
    std::int64_t cost = cost_ns_;
    if (inject_every_ != 0 && (tick.run + 1) % inject_every_ == 0) cost += extra_ns_;
    workload_->consume_ns(cost);
    heartbeat_.publish(tick, HeartbeatMsg{tick.frame, tick.run, tick.release_ns});
  }

  void hold_safe(const Tick& tick) override {
    static_cast<void>(tick);
    ++hold_safe_calls_;
  }

  std::uint64_t hold_safe_calls() const { return hold_safe_calls_; }

 private:
  Workload* workload_;
  std::int64_t cost_ns_;
  LatestWriter<HeartbeatMsg, 4> heartbeat_;
  std::uint64_t inject_every_ = 0;
  std::int64_t extra_ns_ = 0;
  std::uint64_t hold_safe_calls_ = 0;
};

}  // namespace labmm::core::runtime
