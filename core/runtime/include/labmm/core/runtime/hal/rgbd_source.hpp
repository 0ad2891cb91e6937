#pragma once
// An RGB-D frame source: the wrist camera (drivers/camera: V4L2/OpenCV capture or a recorded
// sequence) on the robot, the synthetic renderer (core/vision) in simulation. core/runtime has
// no OpenCV, so a frame is a pair of plain views into memory the source owns; they stay valid
// until the next try_next() on the same source. Depth is aligned to colour, 16-bit, in
// millimetres (depth_unit_m scales it), 0 meaning "no measurement".
#include <cstdint>

namespace labmm::core::runtime {

// 8-bit interleaved pixels (channels 1 = grey, 3 = BGR), rows `stride_bytes` apart.
struct ImageView8 {
  const std::uint8_t* data = nullptr;
  std::int32_t width = 0;
  std::int32_t height = 0;
  std::int32_t channels = 3;
  std::int32_t stride_bytes = 0;
};

// 16-bit depth, rows `stride_bytes` apart (an empty view: the camera has no depth).
struct DepthView16 {
  const std::uint16_t* data = nullptr;
  std::int32_t width = 0;
  std::int32_t height = 0;
  std::int32_t stride_bytes = 0;
  double depth_unit_m = 0.001;
};

// Pinhole intrinsics of the colour image (depth is aligned to it).
struct PinholeIntrinsics {
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
};

struct RgbdFrame {
  std::int64_t stamp_ns = 0;   // exposure time on the labmm clock
  std::uint64_t sequence = 0;  // increments by one per frame; a gap means dropped frames
  ImageView8 colour;
  DepthView16 depth;
  PinholeIntrinsics intrinsics;
};

enum class FrameStatus : std::uint8_t {
  kOk,           // `frame` holds a new frame
  kNoFrame,      // nothing new yet (never blocks)
  kEndOfStream,  // a recorded sequence has ended
  kError,        // the device failed; reopen it
};

class RgbdSource {
 public:
  virtual ~RgbdSource() = default;
  // Non-blocking: fills `frame` when a new one has arrived since the last call.
  virtual FrameStatus try_next(RgbdFrame& frame) = 0;
};

}  // namespace labmm::core::runtime
