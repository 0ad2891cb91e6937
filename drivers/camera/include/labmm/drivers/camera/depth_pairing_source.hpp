#pragma once
// DepthPairingSource: an RGB-D source made of a colour source and a separate 16-bit depth stream
// (a RealSense D4xx on uvcvideo exposes them as two V4L2 nodes, each with its own timestamps).
// Each colour frame gets the depth frame whose timestamp is nearest to its own, if that is
// within max_skew_ns (reprojected into the colour camera's pixels when a DepthRegistration is
// given); otherwise it goes out with an empty depth view (perception falls back to
// the homography-only pose) and is counted.
//
// The depth stream is drained on every colour frame into a short history (copies, so the
// driver gets its buffers back at once). When the newest depth frame is older than the colour
// frame by more than half the depth period, the next depth frame may be nearer: the source then
// waits for it, at most wait_ms, and only if it can fall within max_skew_ns. So with streams at
// the same rate every colour frame is paired, and no wait is longer than needed. After a wait in
// vain it does not wait again until the depth stream delivers (a stalled depth camera costs
// the colour stream one wait, not one per frame).
//
// try_next() calls the colour source's try_next() and may wait on the depth stream: run it
// where waiting is allowed (ThreadedRgbdSource's thread), not in a cyclic task. Buffers are
// allocated at construction; try_next() does not allocate.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "labmm/core/runtime/hal/rgbd_source.hpp"
#include "labmm/drivers/camera/depth_registration.hpp"
#include "labmm/drivers/camera/depth_stream.hpp"

namespace labmm::drivers::camera {

struct DepthPairingConfig {
  // The depth frames' size: the colour frames' when the depth is registered to colour already,
  // the depth camera's own when a DepthRegistration is given.
  int width_px = 640;
  int height_px = 480;
  double depth_unit_m = 0.001;            // metres per depth count (Z16 on a D4xx: 1 mm by default)
  std::int64_t max_skew_ns = 16'666'667;  // half a frame at 30 fps
  // Added to every depth stamp before the comparison: the difference between the two streams'
  // stamp conventions (a device stamping the end of the frame, the other the start of exposure).
  std::int64_t depth_stamp_offset_ns = 0;
  int wait_ms = 50;  // the longest wait for a nearer, later depth frame
};

struct DepthPairingStats {
  std::uint64_t colour_frames = 0;
  std::uint64_t paired = 0;
  std::uint64_t unpaired = 0;       // no depth frame within max_skew_ns (or colour of another size)
  std::uint64_t depth_frames = 0;   // read from the depth stream
  std::uint64_t wrong_size = 0;     // depth frames of another size than configured: dropped
  std::uint64_t waits = 0;          // times it waited for a later depth frame
  std::uint64_t wait_timeouts = 0;  // ... which did not come in time
  std::int64_t last_skew_ns = 0;    // depth stamp - colour stamp of the last pair
  std::int64_t max_abs_skew_ns = 0;
};

class DepthPairingSource final : public core::runtime::RgbdSource {
 public:
  static constexpr std::size_t kHistory = 4;

  // `registration` (optional) reprojects the chosen depth frame into the colour camera's
  // pixels; without it the depth must be registered already (same size as colour).
  DepthPairingSource(std::unique_ptr<core::runtime::RgbdSource> colour,
                     std::unique_ptr<DepthStream> depth, DepthPairingConfig config,
                     std::unique_ptr<DepthRegistration> registration = nullptr);

  // The colour source's status; kError also when the depth stream fails.
  core::runtime::FrameStatus try_next(core::runtime::RgbdFrame& frame) override;

  const DepthPairingStats& stats() const { return stats_; }

 private:
  struct Slot {
    std::vector<std::uint16_t> pixels;
    std::int64_t stamp_ns = 0;  // with depth_stamp_offset_ns applied
    bool used = false;
  };
  // Reads one depth frame into the history; the stream's status.
  DepthStatus pull(int timeout_ms);
  // True when a later depth frame could be nearer to `colour_ns` than any held.
  bool worth_waiting(std::int64_t colour_ns) const;

  std::unique_ptr<core::runtime::RgbdSource> colour_;
  std::unique_ptr<DepthStream> depth_;
  DepthPairingConfig config_;
  std::unique_ptr<DepthRegistration> registration_;
  std::array<Slot, kHistory> slots_;
  std::size_t next_slot_ = 0;
  std::int64_t newest_ns_ = 0;
  std::int64_t period_ns_ = 0;  // the depth stream's mean frame interval (0: unknown)
  bool have_depth_ = false;
  bool stalled_ = false;  // the last wait timed out and nothing has come since
  DepthPairingStats stats_;
};

}  // namespace labmm::drivers::camera
