#pragma once
// ThreadedRgbdSource: puts a source whose try_next() may block or read files (a V4L2 capture, a
// recorded sequence) behind a thread, so the perception task's try_next() never blocks and
// never allocates. The thread paces the inner source at the frame period (wall clock), copies
// each frame into one of three preallocated buffers and publishes it; try_next() takes the
// newest published buffer (a triple buffer: the reader's views stay valid until its next call,
// the writer never waits). Frames the reader did not take in time are counted and skipped.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "labmm/core/runtime/hal/clock.hpp"
#include "labmm/core/runtime/hal/rgbd_source.hpp"

namespace labmm::firmware {

class ThreadedRgbdSource final : public core::runtime::RgbdSource {
 public:
  // Frames keep the inner source's stamp and sequence (the device's, on the executive's clock);
  // `clock` stamps only a frame that has none. width/height size the buffers (a frame of another
  // size is dropped and counted).
  ThreadedRgbdSource(std::unique_ptr<core::runtime::RgbdSource> inner,
                     const core::runtime::Clock& clock, std::int64_t period_ns, int width_px,
                     int height_px);
  ~ThreadedRgbdSource() override;
  ThreadedRgbdSource(const ThreadedRgbdSource&) = delete;
  ThreadedRgbdSource& operator=(const ThreadedRgbdSource&) = delete;

  core::runtime::FrameStatus try_next(core::runtime::RgbdFrame& frame) override;

  std::uint64_t frames_published() const { return published_.load(); }
  std::uint64_t frames_dropped() const { return dropped_.load(); }
  // The inner source failed or its recording ended: no frame will come any more.
  bool stopped() const { return failed_.load() || ended_.load(); }

 private:
  struct Slot {
    std::vector<std::uint8_t> colour;
    std::vector<std::uint16_t> depth;
    core::runtime::RgbdFrame frame;  // views into colour/depth
  };
  void run();
  bool copy_into(Slot& slot, const core::runtime::RgbdFrame& in);

  std::unique_ptr<core::runtime::RgbdSource> inner_;
  const core::runtime::Clock* clock_;
  std::int64_t period_ns_;
  int width_px_, height_px_;
  std::array<Slot, 3> slots_;
  // Triple-buffer indices: the writer owns write_, the reader read_; `latest_` holds the third
  // index with bit 2 set when it is a frame the reader has not taken yet.
  int write_ = 0;
  int read_ = 1;
  std::atomic<int> latest_{2};
  std::atomic<bool> ended_{false};
  std::atomic<bool> failed_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::thread thread_;
};

}  // namespace labmm::firmware
