#include "labmm/drivers/camera/recorded_sequence_source.hpp"

#include <cstdio>
#include <utility>

#include <opencv2/imgcodecs.hpp>

#include "labmm/core/vision/image_files.hpp"

namespace labmm::drivers::camera {

namespace rt = core::runtime;

RecordedSequenceSource::RecordedSequenceSource(RecordedSequenceConfig config)
    : config_(std::move(config)) {}

std::string RecordedSequenceSource::colour_name(std::uint64_t i) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "colour_%06llu.png", static_cast<unsigned long long>(i));
  return buf;
}

std::string RecordedSequenceSource::depth_name(std::uint64_t i) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "depth_%06llu.png", static_cast<unsigned long long>(i));
  return buf;
}

rt::FrameStatus RecordedSequenceSource::try_next(rt::RgbdFrame& frame) {
  colour_ = core::vision::load_image(config_.folder + "/" + colour_name(index_), cv::IMREAD_COLOR);
  if (colour_.empty()) {
    if (index_ == 0) {
      return rt::FrameStatus::kError;  // no sequence there at all
    }
    if (!config_.loop) {
      return rt::FrameStatus::kEndOfStream;
    }
    index_ = 0;
    colour_ =
        core::vision::load_image(config_.folder + "/" + colour_name(index_), cv::IMREAD_COLOR);
    if (colour_.empty()) {
      return rt::FrameStatus::kError;
    }
  }
  depth_ = core::vision::load_image(config_.folder + "/" + depth_name(index_),
                                    cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
  if (!depth_.empty() && (depth_.type() != CV_16UC1 || depth_.size() != colour_.size())) {
    return rt::FrameStatus::kError;  // depth must be 16-bit and aligned to colour
  }
  frame.stamp_ns =
      config_.first_stamp_ns + static_cast<std::int64_t>(sequence_) * config_.period_ns;
  frame.sequence = sequence_;
  frame.colour = {colour_.data, colour_.cols, colour_.rows, 3,
                  static_cast<std::int32_t>(colour_.step)};
  if (depth_.empty()) {
    frame.depth = {};
  } else {
    frame.depth = {reinterpret_cast<const std::uint16_t*>(depth_.data), depth_.cols, depth_.rows,
                   static_cast<std::int32_t>(depth_.step), config_.depth_unit_m};
  }
  frame.intrinsics = config_.intrinsics;
  ++index_;
  ++sequence_;
  return rt::FrameStatus::kOk;
}

}  // namespace labmm::drivers::camera
