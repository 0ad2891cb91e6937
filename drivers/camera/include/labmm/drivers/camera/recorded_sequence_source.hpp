#pragma once
// Replays a recorded RGB-D sequence: colour_NNNNNN.png (8-bit BGR) and depth_NNNNNN.png (16-bit,
// depth_unit_m per count, millimetres by default; optional) in one folder, numbered from 0, at
// a fixed frame period. Frames are decoded one at a time on try_next(): run it where file reads
// are allowed (a replay tool, a test, or a driver thread), not inside a cyclic task.
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "labmm/core/runtime/hal/rgbd_source.hpp"

namespace labmm::drivers::camera {

struct RecordedSequenceConfig {
  std::string folder;
  std::int64_t period_ns = 33'333'333;  // 30 fps
  std::int64_t first_stamp_ns = 0;
  core::runtime::PinholeIntrinsics intrinsics{615.0, 615.0, 320.0, 240.0};
  bool loop = false;
  double depth_unit_m = 0.001;  // metres per count of the depth PNGs
};

class RecordedSequenceSource : public core::runtime::RgbdSource {
 public:
  explicit RecordedSequenceSource(RecordedSequenceConfig config);
  core::runtime::FrameStatus try_next(core::runtime::RgbdFrame& frame) override;
  std::uint64_t frames_read() const { return index_; }

  // The file names of frame `i` (so recorders write what this reads).
  static std::string colour_name(std::uint64_t i);
  static std::string depth_name(std::uint64_t i);

 private:
  RecordedSequenceConfig config_;
  std::uint64_t index_ = 0;
  std::uint64_t sequence_ = 0;
  cv::Mat colour_;
  cv::Mat depth_;
};

}  // namespace labmm::drivers::camera
