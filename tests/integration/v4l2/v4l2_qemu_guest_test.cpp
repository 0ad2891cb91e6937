// Runs inside the QEMU guest (toolchain/qemu/run_qemu_guest.sh v4l2) on a real kernel video
// driver: vivid, the kernel's virtual V4L2 device, with one capture node (/dev/video0) whose
// input is its webcam. labmm's V4l2DepthCapture negotiates a 16-bit format (vivid offers Y16,
// the D435 Z16: the same little-endian 16-bit layout), streams mmap'd buffers, and the frames
// are checked against what vivid draws: its default test pattern, 75 % colour bars, whose luma
// falls bar by bar from white to black. Also the sizes, the driver's sequence and monotonic
// timestamps at the frame rate asked for, a poll timeout, and errors that name device and call.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "labmm/drivers/linux/monotonic_clock.hpp"
#include "labmm/drivers/linux/v4l2_depth_capture.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace lx = labmm::drivers::linux;

constexpr const char* kDevice = "/dev/video0";
constexpr int kWidth = 640;
constexpr int kHeight = 480;

std::int64_t monotonic_now_ns() {
  return lx::MonotonicClock().now_ns();
}

// vivid's webcam runs 640x480 at up to 25 fps (its larger sizes allow fewer intervals).
constexpr double kFps = 25.0;

lx::V4l2DepthOptions options(double fps = kFps) {
  lx::V4l2DepthOptions o;
  o.device = kDevice;
  o.width_px = kWidth;
  o.height_px = kHeight;
  o.fps = fps;
  return o;
}

std::uint16_t pixel(const lx::V4l2DepthFrame& f, int x, int y) {
  std::uint16_t v = 0;
  std::memcpy(&v, reinterpret_cast<const std::uint8_t*>(f.data) + f.stride_bytes * y + 2 * x, 2);
  return v;
}

// The 8 bars' values at their centres, on row y.
std::vector<std::uint16_t> bar_values(const lx::V4l2DepthFrame& f, int y) {
  std::vector<std::uint16_t> v;
  for (int i = 0; i < 8; ++i) v.push_back(pixel(f, (2 * i + 1) * f.width / 16, y));
  return v;
}

TEST(V4l2OnVivid, NegotiatesA16BitFormat) {
  lx::V4l2DepthCapture cap(options());
  ASSERT_TRUE(cap.open()) << cap.error();
  std::string listed;
  for (std::uint32_t f : cap.offered_formats()) listed += lx::fourcc_text(f) + " ";
  std::printf("vivid: driver '%s' card '%s', %zu formats: %s\n", cap.driver().c_str(),
              cap.card().c_str(), cap.offered_formats().size(), listed.c_str());
  std::printf("vivid: negotiated %s %dx%d stride %d bytes, %u bytes/frame, %.3f fps, %zu buffers\n",
              lx::fourcc_text(cap.pixel_format()).c_str(), kWidth, kHeight, cap.stride_bytes(),
              cap.image_bytes(), cap.fps(), cap.buffer_count());
  EXPECT_EQ(cap.driver(), "vivid");
  const auto& offered = cap.offered_formats();
  const bool has_z16 =
      std::find(offered.begin(), offered.end(), lx::kPixelFormatZ16) != offered.end();
  // Z16 is preferred when offered, Y16 the fallback.
  EXPECT_EQ(cap.pixel_format(), has_z16 ? lx::kPixelFormatZ16 : lx::kPixelFormatY16);
  EXPECT_GE(cap.stride_bytes(), kWidth * 2);
  EXPECT_GE(cap.image_bytes(), static_cast<std::uint32_t>(cap.stride_bytes() * kHeight));
  EXPECT_GE(cap.buffer_count(), 2u);
  EXPECT_NEAR(cap.fps(), kFps, 1e-6);
}

TEST(V4l2OnVivid, AFrameRateTheDriverCannotDoIsReportedNotRefused) {
  lx::V4l2DepthCapture cap(options(30.0));  // beyond the webcam's 25 fps at 640x480
  ASSERT_TRUE(cap.open()) << cap.error();
  EXPECT_NEAR(cap.fps(), 25.0, 1e-6);
}

TEST(V4l2OnVivid, CapturesTheTestPatternInSequenceWithMonotonicStamps) {
  lx::V4l2DepthCapture cap(options());
  ASSERT_TRUE(cap.open()) << cap.error();
  const int frames = static_cast<int>(labmm::test::case_count(60));
  std::vector<std::int64_t> stamps;
  std::vector<std::uint32_t> sequences;
  std::uint32_t last_sequence = 0;
  std::uint64_t gaps_seen = 0;
  std::vector<std::uint16_t> first_bars;
  for (int i = 0; i < frames; ++i) {
    lx::V4l2DepthFrame f;
    ASSERT_EQ(cap.next(f, 2000), lx::V4l2Status::kOk) << "frame " << i << ": " << cap.error();
    const std::int64_t now = monotonic_now_ns();
    ASSERT_EQ(f.width, kWidth);
    ASSERT_EQ(f.height, kHeight);
    ASSERT_GE(f.bytes_used, cap.image_bytes());
    EXPECT_FALSE(f.error_flag);
    ASSERT_TRUE(f.monotonic_stamp) << "the driver's stamps are not CLOCK_MONOTONIC";
    // vivid stamps the end of the frame (no TSTAMP_SRC_SOE) as the time it started filling
    // the buffer plus one frame period, so a stamp may lie up to a period after the dequeue;
    // a stale buffer would be far older.
    EXPECT_FALSE(f.start_of_exposure);
    EXPECT_LE(f.stamp_ns, now + static_cast<std::int64_t>(1e9 / kFps)) << "frame " << i;
    EXPECT_GT(f.stamp_ns, now - 1'000'000'000) << "frame " << i;
    // vivid skips sequence numbers when the guest is too slow to queue a buffer in time (its
    // timing, which a loaded host sets); the code's part is to keep the driver's numbers, never
    // repeat or reorder a frame, and count every gap, which the capture's stats must match.
    if (i > 0) {
      ASSERT_GT(f.sequence, last_sequence) << "frame " << i;
      gaps_seen += f.sequence - last_sequence - 1;
      EXPECT_GT(f.stamp_ns, stamps.back()) << "frame " << i;
    }
    last_sequence = f.sequence;
    sequences.push_back(f.sequence);
    stamps.push_back(f.stamp_ns);

    // vivid's pattern, not an empty buffer: 75 % colour bars, luma falling from white to
    // black; the bars are vertical, so two rows of the lower half (below the text vivid
    // writes at the top) agree, and the pattern does not move from frame to frame.
    const std::vector<std::uint16_t> bars = bar_values(f, kHeight * 3 / 4);
    if (i == 0) {
      std::printf("vivid: bar values on row %d:", kHeight * 3 / 4);
      for (std::uint16_t v : bars) std::printf(" %u", v);
      std::printf("\n");
      first_bars = bars;
    }
    for (std::size_t b = 1; b < bars.size(); ++b) {
      EXPECT_GT(bars[b - 1], bars[b]) << "frame " << i << " bar " << b;
    }
    EXPECT_GT(bars.front(), 0x8000u);  // 75 % white, in the 16-bit range
    EXPECT_EQ(bars, bar_values(f, kHeight - 2)) << "frame " << i;
    EXPECT_EQ(bars, first_bars) << "frame " << i;
  }
  EXPECT_EQ(cap.stats().frames, static_cast<std::uint64_t>(frames));
  EXPECT_EQ(cap.stats().sequence_gaps, gaps_seen);
  std::printf("vivid: %llu frames skipped by the driver in %d\n",
              static_cast<unsigned long long>(gaps_seen), frames);
  // The driver's frame interval: the median of the stamp differences per sequence step is 1/25 s.
  std::vector<std::int64_t> dt;
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    dt.push_back((stamps[i] - stamps[i - 1]) / (sequences[i] - sequences[i - 1]));
  }
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double median_ms = static_cast<double>(dt[dt.size() / 2]) / 1e6;
  std::printf("vivid: %d frames, median interval %.3f ms\n", frames, median_ms);
  EXPECT_NEAR(median_ms, 1000.0 / kFps, 1000.0 / kFps * 0.1);
}

TEST(V4l2OnVivid, TheFrameRateAskedForIsTheOneDelivered) {
  lx::V4l2DepthCapture cap(options(15.0));
  ASSERT_TRUE(cap.open()) << cap.error();
  EXPECT_NEAR(cap.fps(), 15.0, 1e-6);
  std::vector<std::int64_t> stamps;
  std::vector<std::uint32_t> sequences;
  for (int i = 0; i < 6; ++i) {
    lx::V4l2DepthFrame f;
    ASSERT_EQ(cap.next(f, 2000), lx::V4l2Status::kOk) << cap.error();
    stamps.push_back(f.stamp_ns);
    sequences.push_back(f.sequence);
  }
  // Per sequence step: frames vivid skipped while the guest was slow are not intervals.
  ASSERT_GT(sequences.back(), sequences.front());
  const double mean_ms = static_cast<double>(stamps.back() - stamps.front()) /
                         (sequences.back() - sequences.front()) / 1e6;
  EXPECT_NEAR(mean_ms, 1000.0 / 15.0, 1000.0 / 15.0 * 0.1);
}

TEST(V4l2OnVivid, PollTimesOutBetweenFrames) {
  lx::V4l2DepthCapture cap(options(1.0));  // one frame a second
  ASSERT_TRUE(cap.open()) << cap.error();
  lx::V4l2DepthFrame f;
  ASSERT_EQ(cap.next(f, 3000), lx::V4l2Status::kOk) << cap.error();
  const std::int64_t t0 = monotonic_now_ns();
  EXPECT_EQ(cap.next(f, 100), lx::V4l2Status::kTimeout);
  const double waited_ms = static_cast<double>(monotonic_now_ns() - t0) / 1e6;
  EXPECT_GE(waited_ms, 90.0);
  EXPECT_LT(waited_ms, 900.0);
  EXPECT_EQ(cap.stats().timeouts, 1u);
}

TEST(V4l2OnVivid, ReopensAfterClose) {
  lx::V4l2DepthCapture cap(options());
  for (int round = 0; round < 3; ++round) {
    ASSERT_TRUE(cap.open()) << "round " << round << ": " << cap.error();
    lx::V4l2DepthFrame f;
    ASSERT_EQ(cap.next(f, 2000), lx::V4l2Status::kOk) << cap.error();
    cap.close();
    EXPECT_FALSE(cap.is_open());
    EXPECT_EQ(cap.next(f, 0), lx::V4l2Status::kError);
  }
}

TEST(V4l2OnVivid, ErrorsNameTheDeviceAndTheCall) {
  {
    lx::V4l2DepthOptions o = options();
    o.device = "/dev/video9";
    lx::V4l2DepthCapture cap(o);
    EXPECT_FALSE(cap.open());
    EXPECT_NE(cap.error().find("/dev/video9: open:"), std::string::npos) << cap.error();
  }
  {
    lx::V4l2DepthOptions o = options();
    o.formats = {lx::fourcc('L', 'M', 'M', '0')};
    lx::V4l2DepthCapture cap(o);
    EXPECT_FALSE(cap.open());
    EXPECT_NE(cap.error().find("/dev/video0: VIDIOC_ENUM_FMT: none of LMM0 offered"),
              std::string::npos)
        << cap.error();
    EXPECT_NE(cap.error().find("Y16"), std::string::npos) << cap.error();  // what it lists
  }
  {
    lx::V4l2DepthOptions o = options();
    o.width_px = 641;  // not one of the webcam's sizes: the driver adjusts, which is refused
    o.height_px = 481;
    lx::V4l2DepthCapture cap(o);
    EXPECT_FALSE(cap.open());
    EXPECT_NE(cap.error().find("VIDIOC_S_FMT: asked"), std::string::npos) << cap.error();
    EXPECT_FALSE(cap.is_open());
  }
  {
    // The node streams to one owner: a second capture is refused while the first streams.
    lx::V4l2DepthCapture first(options());
    ASSERT_TRUE(first.open()) << first.error();
    lx::V4l2DepthCapture second(options());
    EXPECT_FALSE(second.open());
    EXPECT_NE(second.error().find("/dev/video0: VIDIOC_"), std::string::npos) << second.error();
    EXPECT_NE(second.error().find("busy"), std::string::npos) << second.error();
    std::printf("vivid: a second capture: %s\n", second.error().c_str());
  }
}

}  // namespace
