#pragma once
// Real-time set-up of the calling thread: CPU affinity, SCHED_FIFO and (process-wide) mlockall.
// Called by each executive thread as its first action — a thread created by a pinned SCHED_FIFO
// thread inherits its mask and policy and may never run, so nothing is set from outside.
// Whatever the system refuses (no CAP_SYS_NICE, a CPU that does not exist, RLIMIT_MEMLOCK) is
// reported, not fatal: the same schedule then runs without it.
#include <string>

namespace labmm::drivers::linux {

struct RtRequest {
  int cpu = -1;           // pin to this CPU; -1: leave the mask alone
  int fifo_priority = 0;  // SCHED_FIFO priority 1..99; 0: stay SCHED_OTHER
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE)
};

struct RtResult {
  bool pinned = false;
  bool fifo = false;
  bool memory_locked = false;
  std::string warnings;  // one line per refused request; empty when everything was granted
};

// Applies `request` to the calling thread.
RtResult configure_current_thread(const RtRequest& request);

// The number of CPUs this process may run on.
int available_cpus();

}  // namespace labmm::drivers::linux
