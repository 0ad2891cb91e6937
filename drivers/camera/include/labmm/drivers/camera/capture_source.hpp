#pragma once
// A colour camera through OpenCV's capture (V4L2 on Linux): a USB camera or the colour stream of
// a depth camera exposed as a V4L2 device. Its frames carry no depth; a depth camera's 16-bit
// stream (another V4L2 node) is paired with them by timestamp in DepthPairingSource, else
// perception uses IPPE. grab() waits for the next frame: call it from a driver thread, never
// from a cyclic task.
#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "labmm/core/runtime/hal/rgbd_source.hpp"

namespace cv {
class VideoCapture;
}

namespace labmm::drivers::camera {

struct CaptureConfig {
  int device = 0;    // /dev/videoN
  std::string path;  // or a file / URL (overrides device when set)
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;
  core::runtime::PinholeIntrinsics intrinsics{615.0, 615.0, 320.0, 240.0};
};

class CaptureSource : public core::runtime::RgbdSource {
 public:
  explicit CaptureSource(CaptureConfig config);
  ~CaptureSource() override;
  bool open();
  // Blocks until the device delivers a frame; `stamp_ns` is the caller's clock at the grab.
  bool grab(std::int64_t stamp_ns);
  // The same, stamped with the driver's own buffer timestamp (OpenCV's V4L2 backend reports it
  // as CAP_PROP_POS_MSEC: CLOCK_MONOTONIC, the clock a depth stream's V4L2 stamps are on), or
  // 0 when the backend has none. This is the stamp to pair depth frames against.
  bool grab();
  core::runtime::FrameStatus try_next(core::runtime::RgbdFrame& frame) override;

 private:
  CaptureConfig config_;
  std::unique_ptr<cv::VideoCapture> capture_;
  cv::Mat colour_;
  std::int64_t stamp_ns_ = 0;
  std::uint64_t sequence_ = 0;
  bool fresh_ = false;
  bool failed_ = false;
};

}  // namespace labmm::drivers::camera
