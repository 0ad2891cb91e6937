#pragma once
// A 16-bit depth stream as the RGB-D pairing sees it: frames with the device's own timestamps,
// on the same clock as the colour stream's (CLOCK_MONOTONIC for V4L2 devices). The robot's
// implementation wraps drivers/linux's V4l2DepthCapture (firmware_like, which may name both);
// tests use a scripted fake. core/runtime has no such interface because only the pairing needs
// it: perception sees RgbdFrames.
#include <cstdint>

#include "labmm/core/runtime/hal/rgbd_source.hpp"

namespace labmm::drivers::camera {

// One depth frame, valid until the next next() on the same stream (the view's depth_unit_m is
// not read: the pairing applies the configured unit).
struct DepthFrame16 {
  core::runtime::DepthView16 image;
  std::int64_t stamp_ns = 0;  // the device's timestamp, on the colour stream's clock
  std::uint64_t sequence = 0;
};

enum class DepthStatus : std::uint8_t {
  kOk,       // `frame` holds a new frame
  kTimeout,  // none arrived within the timeout
  kError,    // the device failed
};

class DepthStream {
 public:
  virtual ~DepthStream() = default;
  // The next frame, waiting at most timeout_ms for it (0: only one already there).
  virtual DepthStatus next(DepthFrame16& frame, int timeout_ms) = 0;
};

}  // namespace labmm::drivers::camera
