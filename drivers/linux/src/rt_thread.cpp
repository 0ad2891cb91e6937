#include "labmm/drivers/linux/rt_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace labmm::drivers::linux {
namespace {
std::string why(int err) { return std::strerror(err); }
}  // namespace

RtResult configure_current_thread(const RtRequest& request) {
  RtResult r;
  if (request.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(request.cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (err == 0) {
      r.pinned = true;
    } else {
      r.warnings += "affinity to cpu " + std::to_string(request.cpu) + " refused: " + why(err) +
                    "; running unpinned\n";
    }
  }
  if (request.fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = request.fifo_priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (err == 0) {
      r.fifo = true;
    } else {
      r.warnings += "SCHED_FIFO " + std::to_string(request.fifo_priority) + " refused: " + why(err) +
                    "; same schedule under SCHED_OTHER\n";
    }
  }
  if (request.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
    } else {
      r.warnings += "mlockall refused: " + why(errno) + "; page faults may add latency\n";
    }
  }
  return r;
}

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return CPU_COUNT(&set);
}

}  // namespace labmm::drivers::linux
