#pragma once
// VirtualExecutive: every core's executive in one thread, in virtual time, with the same logical
// schedule as the wall-clock executive (drivers/linux). Each core has its own virtual CPU clock
// (how far that core has got); the runner always starts the pending frame with the earliest start
// time (ties: lower core first), after jumping the shared world clock there, which steps the
// simulation (VirtualClock's hook). A frame starts at max(its boundary, the core's previous work),
// exactly as a late wall-clock frame does, so responses equal the table's analysis when tasks take
// their budgets. Deterministic: nothing depends on the host's speed.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "labmm/core/runtime/core_executive.hpp"
#include "labmm/core/runtime/virtual_clock.hpp"

namespace labmm::core::runtime {

class VirtualExecutive {
 public:
  // `world` is the simulation's clock (its hook steps physics); it must outlive this object.
  // Wiring is two-step because stand-in workloads need the CPU clocks: construct, make the tasks
  // (VirtualWorkload(cpu_clock(c))), then bind_tasks().
  VirtualExecutive(const TaskTable& table, VirtualClock& world,
                   std::uint64_t stats_every_frames = 50);

  // tasks_by_id[i] runs TaskSpec id i (see CoreExecutive). Once.
  void bind_tasks(std::span<CyclicTask* const> tasks_by_id);

  // Calls every task's init(), core by core.
  void init_tasks();

  // Runs until every core has run `frames` more frames. Throws WiringError before bind_tasks().
  void run_frames(std::uint64_t frames);

  CoreExecutive& core(int c) { return *cores_[static_cast<std::size_t>(c)]; }
  const CoreExecutive& core(int c) const { return *cores_[static_cast<std::size_t>(c)]; }
  // The virtual CPU clock of core c: stand-in workloads consume time on it (VirtualWorkload).
  VirtualClock& cpu_clock(int c) { return *cpu_[static_cast<std::size_t>(c)]; }
  std::int64_t origin_ns() const { return origin_ns_; }

 private:
  const TaskTable* table_;
  VirtualClock* world_;
  std::int64_t origin_ns_;
  std::uint64_t stats_every_frames_;
  std::vector<std::unique_ptr<CoreExecutive>> cores_;
  std::vector<std::unique_ptr<VirtualClock>> cpu_;
  std::vector<std::uint64_t> next_frame_;
};

}  // namespace labmm::core::runtime
