#include "labmm/drivers/camera/capture_source.hpp"

#include <utility>

#include <opencv2/videoio.hpp>

namespace labmm::drivers::camera {

namespace rt = core::runtime;

CaptureSource::CaptureSource(CaptureConfig config) : config_(std::move(config)) {}

CaptureSource::~CaptureSource() = default;

bool CaptureSource::open() {
  capture_ = std::make_unique<cv::VideoCapture>();
  // A device node goes to OpenCV's V4L2 backend by name: left to CAP_ANY a path may be tried by
  // FFmpeg or GStreamer first, whose frames do not carry the driver's timestamps (the depth
  // pairing compares those).
  const bool device_node = config_.path.rfind("/dev/", 0) == 0;
  const bool ok = config_.path.empty()
                      ? capture_->open(config_.device, cv::CAP_V4L2)
                      : capture_->open(config_.path, device_node ? cv::CAP_V4L2 : cv::CAP_ANY);
  if (!ok) {
    failed_ = true;
    return false;
  }
  capture_->set(cv::CAP_PROP_FRAME_WIDTH, config_.width_px);
  capture_->set(cv::CAP_PROP_FRAME_HEIGHT, config_.height_px);
  capture_->set(cv::CAP_PROP_FPS, config_.fps);
  capture_->set(cv::CAP_PROP_BUFFERSIZE, 1);  // the newest frame, not a queue of old ones
  failed_ = false;
  return true;
}

bool CaptureSource::grab(std::int64_t stamp_ns) {
  if (!capture_ || !capture_->isOpened() || !capture_->read(colour_) || colour_.empty()) {
    failed_ = true;
    return false;
  }
  stamp_ns_ = stamp_ns;
  ++sequence_;
  fresh_ = true;
  return true;
}

bool CaptureSource::grab() {
  if (!grab(0)) return false;
  const double ms = capture_->get(cv::CAP_PROP_POS_MSEC);
  stamp_ns_ = ms > 0.0 ? static_cast<std::int64_t>(ms * 1e6) : 0;
  return true;
}

rt::FrameStatus CaptureSource::try_next(rt::RgbdFrame& frame) {
  if (failed_) {
    return rt::FrameStatus::kError;
  }
  if (!fresh_) {
    return rt::FrameStatus::kNoFrame;
  }
  fresh_ = false;
  frame.stamp_ns = stamp_ns_;
  frame.sequence = sequence_;
  frame.colour = {colour_.data, colour_.cols, colour_.rows, colour_.channels(),
                  static_cast<std::int32_t>(colour_.step)};
  frame.depth = {};
  frame.intrinsics = config_.intrinsics;
  return rt::FrameStatus::kOk;
}

}  // namespace labmm::drivers::camera
