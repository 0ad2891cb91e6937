#pragma once
// A colour camera through OpenCV's capture (V4L2 on Linux): a USB camera or the colour stream of
// a depth camera exposed as a V4L2 device. Depth is not available this way (librealsense is not
// packaged for this build), so frames carry an empty depth view and perception uses IPPE.
// grab() waits for the next frame: call it from a driver thread, never from a cyclic task.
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
