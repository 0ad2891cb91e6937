#include "labmm/core/runtime/virtual_executive.hpp"

#include <algorithm>

#include "labmm/core/runtime/wiring_error.hpp"

namespace labmm::core::runtime {

VirtualExecutive::VirtualExecutive(const TaskTable& table, VirtualClock& world,
                                   std::uint64_t stats_every_frames)
    : table_(&table),
      world_(&world),
      origin_ns_(world.now_ns()),
      stats_every_frames_(stats_every_frames) {
  for (int c = 0; c < table.cores(); ++c) {
    cpu_.push_back(std::make_unique<VirtualClock>(origin_ns_));
    next_frame_.push_back(0);
  }
}

void VirtualExecutive::bind_tasks(std::span<CyclicTask* const> tasks_by_id) {
  if (!cores_.empty()) throw WiringError("virtual executive: tasks already bound");
  for (int c = 0; c < table_->cores(); ++c) {
    cores_.push_back(std::make_unique<CoreExecutive>(*table_, c, tasks_by_id, stats_every_frames_));
  }
}

void VirtualExecutive::init_tasks() {
  for (auto& c : cores_) c->init_tasks();
}

void VirtualExecutive::run_frames(std::uint64_t frames) {
  if (cores_.empty()) throw WiringError("virtual executive: run before bind_tasks()");
  const std::int64_t base_ns = table_->base_frame_ns();
  std::array<std::uint64_t, TaskTable::kMaxCores> end{};
  for (std::size_t c = 0; c < cores_.size(); ++c) end[c] = next_frame_[c] + frames;
  for (;;) {
    int pick = -1;
    std::int64_t pick_start = 0;
    for (std::size_t c = 0; c < cores_.size(); ++c) {
      if (next_frame_[c] >= end[c]) continue;
      const std::int64_t boundary = origin_ns_ + static_cast<std::int64_t>(next_frame_[c]) * base_ns;
      const std::int64_t start = std::max(boundary, cpu_[c]->now_ns());
      if (pick < 0 || start < pick_start) {
        pick = static_cast<int>(c);
        pick_start = start;
      }
    }
    if (pick < 0) return;
    const auto c = static_cast<std::size_t>(pick);
    world_->sleep_until_ns(pick_start);
    cpu_[c]->sleep_until_ns(pick_start);
    cores_[c]->run_frame(next_frame_[c], origin_ns_, *cpu_[c]);
    ++next_frame_[c];
  }
}

}  // namespace labmm::core::runtime
