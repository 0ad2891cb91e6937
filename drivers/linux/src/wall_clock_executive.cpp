#include "labmm/drivers/linux/wall_clock_executive.hpp"

#include <cstdio>

namespace labmm::drivers::linux {

namespace rt = core::runtime;

WallClockExecutive::WallClockExecutive(const rt::TaskTable& table,
                                       std::span<rt::CyclicTask* const> tasks_by_id,
                                       WallClockOptions options)
    : table_(&table), options_(options), rt_(static_cast<std::size_t>(table.cores())) {
  for (int c = 0; c < table.cores(); ++c) {
    cores_.push_back(
        std::make_unique<rt::CoreExecutive>(table, c, tasks_by_id, options_.stats_every_frames));
  }
}

WallClockExecutive::~WallClockExecutive() {
  stop();
  join();
}

void WallClockExecutive::start(std::uint64_t frames) {
  stop_.store(false, std::memory_order_relaxed);
  origin_ns_ = clock_.now_ns() + options_.start_delay_ns;
  for (int c = 0; c < table_->cores(); ++c) {
    threads_.emplace_back([this, c, frames] { run_core(c, frames); });
  }
}

void WallClockExecutive::stop() { stop_.store(true, std::memory_order_relaxed); }

void WallClockExecutive::join() {
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

void WallClockExecutive::run_core(int c, std::uint64_t frames) {
  const auto ci = static_cast<std::size_t>(c);
  RtRequest request;
  request.cpu = options_.cpu[ci];
  request.fifo_priority = options_.fifo_priority;
  request.lock_memory = options_.lock_memory;
  rt_[ci] = configure_current_thread(request);
  if (options_.warn_to_stderr && !rt_[ci].warnings.empty()) {
    std::fprintf(stderr, "labmm: warning: executive core %d: %s", c, rt_[ci].warnings.c_str());
  }
  rt::CoreExecutive& exec = *cores_[ci];
  exec.init_tasks();
  const std::int64_t base_ns = table_->base_frame_ns();
  for (std::uint64_t f = 0; frames == 0 || f < frames; ++f) {
    if (stop_.load(std::memory_order_relaxed)) break;
    clock_.sleep_until_ns(origin_ns_ + static_cast<std::int64_t>(f) * base_ns);
    exec.run_frame(f, origin_ns_, clock_);
  }
}

}  // namespace labmm::drivers::linux
