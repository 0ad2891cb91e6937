#include "commands/threaded_rgbd_source.hpp"

#include <chrono>
#include <cstring>

namespace labmm::firmware {

namespace rt = core::runtime;

namespace {
constexpr int kFresh = 4;  // bit of latest_: a frame not yet taken by the reader
}

ThreadedRgbdSource::ThreadedRgbdSource(std::unique_ptr<rt::RgbdSource> inner,
                                       const rt::Clock& clock, std::int64_t period_ns, int width_px,
                                       int height_px)
    : inner_(std::move(inner)),
      clock_(&clock),
      period_ns_(period_ns),
      width_px_(width_px),
      height_px_(height_px) {
  for (Slot& s : slots_) {
    s.colour.resize(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * 3);
    s.depth.resize(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px));
  }
  thread_ = std::thread([this] { run(); });
}

ThreadedRgbdSource::~ThreadedRgbdSource() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

bool ThreadedRgbdSource::copy_into(Slot& slot, const rt::RgbdFrame& in) {
  if (in.colour.width != width_px_ || in.colour.height != height_px_ || in.colour.channels != 3) {
    return false;
  }
  const std::size_t row = static_cast<std::size_t>(width_px_) * 3;
  for (int y = 0; y < height_px_; ++y) {
    std::memcpy(slot.colour.data() + row * static_cast<std::size_t>(y),
                in.colour.data + static_cast<std::ptrdiff_t>(in.colour.stride_bytes) * y, row);
  }
  slot.frame = in;
  slot.frame.colour.data = slot.colour.data();
  slot.frame.colour.stride_bytes = static_cast<std::int32_t>(row);
  if (in.depth.data != nullptr && in.depth.width == width_px_ && in.depth.height == height_px_) {
    const std::size_t drow = static_cast<std::size_t>(width_px_) * sizeof(std::uint16_t);
    for (int y = 0; y < height_px_; ++y) {
      std::memcpy(
          reinterpret_cast<std::uint8_t*>(slot.depth.data()) + drow * static_cast<std::size_t>(y),
          reinterpret_cast<const std::uint8_t*>(in.depth.data) +
              static_cast<std::ptrdiff_t>(in.depth.stride_bytes) * y,
          drow);
    }
    slot.frame.depth.data = slot.depth.data();
    slot.frame.depth.stride_bytes = static_cast<std::int32_t>(drow);
  } else {
    slot.frame.depth = rt::DepthView16{};
  }
  return true;
}

void ThreadedRgbdSource::run() {
  auto next = std::chrono::steady_clock::now();
  while (!stop_) {
    rt::RgbdFrame in;
    const rt::FrameStatus st = inner_->try_next(in);
    if (st == rt::FrameStatus::kEndOfStream) {
      ended_ = true;
      return;
    }
    if (st == rt::FrameStatus::kError) {
      failed_ = true;
      return;
    }
    if (st == rt::FrameStatus::kOk) {
      Slot& slot = slots_[static_cast<std::size_t>(write_)];
      if (copy_into(slot, in)) {
        // The device's stamp and sequence stay: the object's velocity is computed from the
        // exposure times, and a sequence gap is how a reader sees a frame the device dropped.
        // Only a source without a stamp gets the copy time on the executive's clock.
        if (slot.frame.stamp_ns == 0) slot.frame.stamp_ns = clock_->now_ns();
        const int previous = latest_.exchange(write_ | kFresh, std::memory_order_acq_rel);
        if (previous & kFresh) ++dropped_;  // the reader never took the previous one
        write_ = previous & 3;
        ++published_;
      } else {
        ++dropped_;
      }
    }
    next += std::chrono::nanoseconds(period_ns_);
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now;
    std::this_thread::sleep_until(next);
  }
}

rt::FrameStatus ThreadedRgbdSource::try_next(rt::RgbdFrame& frame) {
  if ((latest_.load(std::memory_order_acquire) & kFresh) == 0) {
    if (failed_) return rt::FrameStatus::kError;
    return ended_ ? rt::FrameStatus::kEndOfStream : rt::FrameStatus::kNoFrame;
  }
  read_ = latest_.exchange(read_, std::memory_order_acq_rel) & 3;
  frame = slots_[static_cast<std::size_t>(read_)].frame;
  return rt::FrameStatus::kOk;
}

}  // namespace labmm::firmware
