#pragma once
// Tick: what a cyclic task is told at each release. It is the task's only notion of time: the
// schedule depends on the frame count alone, so a task that uses release_ns instead of reading a
// clock behaves the same in simulation and on hardware.
#include <cstdint>

namespace labmm::core::runtime {

struct Tick {
  std::uint64_t frame = 0;          // base-frame index of this release (logical time)
  std::int64_t release_ns = 0;      // nominal release: frame * base_frame_ns on the run's clock
  std::int64_t period_ns = 0;       // the task's period
  std::uint32_t period_frames = 1;  // the task's period in base frames
  std::uint64_t run = 0;            // releases of this task before this one

  // Logical execution time: what a task publishes in this release becomes visible to readers at
  // its next release boundary (its deadline), whichever core they run on and however late.
  std::uint64_t visible_frame() const { return frame + period_frames; }
};

}  // namespace labmm::core::runtime
