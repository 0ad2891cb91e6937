#pragma once
// WallClockExecutive: one thread per core of the task table, each pinned to its CPU, SCHED_FIFO
// and mlockall where allowed (set by the thread itself as it starts), sleeping to each absolute
// frame boundary with clock_nanosleep(TIMER_ABSTIME) and running the frame's due tasks
// (core::runtime::CoreExecutive). Threads only block between frames; they never spin-wait. A
// frame that starts late runs at once, so the sequence of frames is the virtual executive's.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "labmm/core/runtime/core_executive.hpp"
#include "labmm/drivers/linux/monotonic_clock.hpp"
#include "labmm/drivers/linux/rt_thread.hpp"

namespace labmm::drivers::linux {

struct WallClockOptions {
  // CPU of each table core (table core c runs on cpu[c]).
  std::array<int, core::runtime::TaskTable::kMaxCores> cpu{0, 1, 2, 3};
  int fifo_priority = 80;  // above threaded IRQs (50), below watchdogs (99)
  bool lock_memory = true;
  bool warn_to_stderr = true;  // print RtResult warnings as each thread starts
  std::int64_t start_delay_ns = 50'000'000;  // first boundary after start(): time for init()
  std::uint64_t stats_every_frames = 50;
};

class WallClockExecutive {
 public:
  WallClockExecutive(const core::runtime::TaskTable& table,
                     std::span<core::runtime::CyclicTask* const> tasks_by_id,
                     WallClockOptions options = {});
  ~WallClockExecutive();
  WallClockExecutive(const WallClockExecutive&) = delete;
  WallClockExecutive& operator=(const WallClockExecutive&) = delete;

  // Starts the core threads; each calls its tasks' init(), then runs `frames` frames (0: until
  // stop()). The first frame boundary is start_delay_ns from now.
  void start(std::uint64_t frames = 0);
  // Asks the threads to stop after their current frame.
  void stop();
  // Waits for the threads to end.
  void join();

  std::int64_t origin_ns() const { return origin_ns_; }
  const core::runtime::CoreExecutive& core(int c) const { return *cores_[static_cast<std::size_t>(c)]; }
  // What each core thread obtained (valid after join()).
  const RtResult& rt_result(int c) const { return rt_[static_cast<std::size_t>(c)]; }

 private:
  void run_core(int c, std::uint64_t frames);

  const core::runtime::TaskTable* table_;
  WallClockOptions options_;
  MonotonicClock clock_;
  std::vector<std::unique_ptr<core::runtime::CoreExecutive>> cores_;
  std::vector<RtResult> rt_;
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
  std::int64_t origin_ns_ = 0;
};

}  // namespace labmm::drivers::linux
