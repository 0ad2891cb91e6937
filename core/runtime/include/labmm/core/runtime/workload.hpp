#pragma once
// Workload: a way to make a task take a given amount of CPU time, for stand-in tasks (tables whose
// real tasks do not exist yet, tests, benchmarks). In virtual time it jumps the core's CPU clock;
// on hardware (drivers/linux SpinWorkload) it computes for that long. Real tasks never use it.
#include <cstdint>

#include "labmm/core/runtime/virtual_clock.hpp"

namespace labmm::core::runtime {

class Workload {
 public:
  virtual ~Workload() = default;
  virtual void consume_ns(std::int64_t ns) = 0;
};

// Consumes virtual CPU time of one core (VirtualExecutive::cpu_clock()).
class VirtualWorkload final : public Workload {
 public:
  explicit VirtualWorkload(VirtualClock& cpu) : cpu_(&cpu) {}
  void consume_ns(std::int64_t ns) override { cpu_->advance_ns(ns); }

 private:
  VirtualClock* cpu_;
};

}  // namespace labmm::core::runtime
