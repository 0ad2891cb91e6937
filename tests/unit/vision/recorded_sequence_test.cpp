// drivers/camera: a recorded RGB-D sequence replays through the RgbdSource hal, frame by frame,
// with stamps at the configured period, an end of stream, and errors for bad depth; the capture
// source reads a video file through the same interface.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "labmm/core/vision/image_files.hpp"
#include "labmm/drivers/camera/capture_source.hpp"
#include "labmm/drivers/camera/recorded_sequence_source.hpp"

namespace cam = labmm::drivers::camera;
namespace rt = labmm::core::runtime;

TEST(RecordedSequenceSource, ReplaysFramesWithStampsThenEnds) {
  const std::string dir = ::testing::TempDir() + "/labmm_recorded";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 3; ++i) {
    cv::Mat c(48, 64, CV_8UC3, cv::Scalar(10 * i, 20, 30));
    cv::Mat d(48, 64, CV_16UC1, cv::Scalar(500 + i));
    ASSERT_TRUE(cv::imwrite(
        dir + "/" + cam::RecordedSequenceSource::colour_name(static_cast<std::uint64_t>(i)), c));
    ASSERT_TRUE(cv::imwrite(
        dir + "/" + cam::RecordedSequenceSource::depth_name(static_cast<std::uint64_t>(i)), d));
  }
  cam::RecordedSequenceConfig cfg;
  cfg.folder = dir;
  cfg.period_ns = 1000;
  cfg.first_stamp_ns = 5;
  cam::RecordedSequenceSource src(cfg);
  rt::RgbdFrame f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(src.try_next(f), rt::FrameStatus::kOk);
    EXPECT_EQ(f.stamp_ns, 5 + 1000 * i);
    EXPECT_EQ(f.sequence, static_cast<std::uint64_t>(i));
    ASSERT_EQ(f.colour.width, 64);
    EXPECT_EQ(f.colour.data[0], 10 * i);
    ASSERT_NE(f.depth.data, nullptr);
    EXPECT_EQ(f.depth.data[0], 500 + i);
  }
  EXPECT_EQ(src.try_next(f), rt::FrameStatus::kEndOfStream);
  cfg.loop = true;
  cam::RecordedSequenceSource looping(cfg);
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(looping.try_next(f), rt::FrameStatus::kOk);
  }
  EXPECT_EQ(f.sequence, 3U);
  EXPECT_EQ(f.colour.data[0], 0);
  // Depth that is not 16-bit is refused, not misread.
  ASSERT_TRUE(cv::imwrite(dir + "/" + cam::RecordedSequenceSource::depth_name(0),
                          cv::Mat(48, 64, CV_8UC1, cv::Scalar(1))));
  cam::RecordedSequenceSource bad(cfg);
  EXPECT_EQ(bad.try_next(f), rt::FrameStatus::kError);
  cfg.folder = dir + "/missing";
  cam::RecordedSequenceSource none(cfg);
  EXPECT_EQ(none.try_next(f), rt::FrameStatus::kError);
}

TEST(CaptureSource, ReadsAVideoFileThroughTheHal) {
  cam::CaptureConfig cfg;
  cfg.path = std::string(labmm::core::vision::kOpenCvDocData) + "/vtest.avi";
  // The clip comes with opencv-doc (toolchain/packages/test.txt): its absence is a broken set-up,
  // not a skip. Whether this OpenCV build can decode it at all is asked of OpenCV directly; only
  // a build without any video backend for it skips (visibly). If OpenCV itself opens the file,
  // the capture source must too: its open() failing then is a failure of the code under test.
  ASSERT_TRUE(std::filesystem::exists(cfg.path)) << cfg.path << " (package opencv-doc)";
  if (!cv::VideoCapture(cfg.path, cv::CAP_ANY).isOpened()) {
    GTEST_SKIP() << "this OpenCV build has no video backend that reads " << cfg.path;
  }
  cam::CaptureSource src(cfg);
  rt::RgbdFrame f;
  ASSERT_TRUE(src.open()) << "OpenCV reads " << cfg.path << " but the capture source did not";
  EXPECT_EQ(src.try_next(f), rt::FrameStatus::kNoFrame);
  ASSERT_TRUE(src.grab(42));
  ASSERT_EQ(src.try_next(f), rt::FrameStatus::kOk);
  EXPECT_EQ(f.stamp_ns, 42);
  EXPECT_GT(f.colour.width, 0);
  EXPECT_EQ(f.depth.data, nullptr);
  EXPECT_EQ(src.try_next(f), rt::FrameStatus::kNoFrame);
}

TEST(CaptureSource, AMissingFileFailsToOpenAndReportsAnError) {
  cam::CaptureConfig cfg;
  cfg.path = ::testing::TempDir() + "/labmm_no_such_clip.avi";
  std::filesystem::remove(cfg.path);
  cam::CaptureSource src(cfg);
  EXPECT_FALSE(src.open());
  rt::RgbdFrame f;
  EXPECT_EQ(src.try_next(f), rt::FrameStatus::kError);
  EXPECT_FALSE(src.grab(1));
}
