// Runs inside the QEMU guest beside v4l2_qemu_guest_test: DepthPairingSource (drivers/camera)
// on the real vivid depth stream, with real poll() waits, against a colour stream played by
// the test (frames at a fixed rate, stamped on CLOCK_MONOTONIC when they are "grabbed", as
// uvcvideo stamps them). Every colour frame that has a depth frame within the bound must get the
// nearest one, and no other frame any; the copy must hold vivid's pattern, and the waits must not
// slow the colour stream down. (Whether a partner exists is the emulated guest's business: vivid's
// timer thread runs late when the host holds the guest back, so "every frame paired" would test
// QEMU on a loaded machine, not the pairing.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

#include "labmm/drivers/camera/depth_pairing_source.hpp"
#include "labmm/drivers/linux/monotonic_clock.hpp"
#include "labmm/drivers/linux/v4l2_depth_capture.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace cam = labmm::drivers::camera;
namespace lx = labmm::drivers::linux;
namespace rt = labmm::core::runtime;

constexpr int kW = 640;
constexpr int kH = 480;

std::int64_t now_ns() {
  return lx::MonotonicClock().now_ns();
}

// The depth node as the pairing's DepthStream (the robot's adapter is the same, in
// firmware_like/commands/run_backends.cpp, which this static guest cannot link).
class VividDepth final : public cam::DepthStream {
 public:
  explicit VividDepth(lx::V4l2DepthOptions o) : cap_(std::move(o)) {}
  lx::V4l2DepthCapture& capture() { return cap_; }
  cam::DepthStatus next(cam::DepthFrame16& out, int timeout_ms) override {
    lx::V4l2DepthFrame f;
    const lx::V4l2Status st = cap_.next(f, timeout_ms);
    if (st == lx::V4l2Status::kTimeout) return cam::DepthStatus::kTimeout;
    if (st == lx::V4l2Status::kError) return cam::DepthStatus::kError;
    out = {{f.data, f.width, f.height, f.stride_bytes, 0.001}, f.stamp_ns, f.sequence};
    stamps.push_back(f.stamp_ns);
    sequences.push_back(f.sequence);
    return cam::DepthStatus::kOk;
  }
  std::vector<std::int64_t> stamps;      // every depth frame read, for the reference answer
  std::vector<std::uint32_t> sequences;  // their V4L2 sequence numbers (a gap: a frame dropped)

 private:
  lx::V4l2DepthCapture cap_;
};

// Blocks until the next frame time, like a grab, and stamps it then.
class PacedColour final : public rt::RgbdSource {
 public:
  explicit PacedColour(std::int64_t period_ns) : period_ns_(period_ns), next_ns_(now_ns()) {
    pixels_.resize(static_cast<std::size_t>(kW * kH * 3));
  }
  rt::FrameStatus try_next(rt::RgbdFrame& f) override {
    next_ns_ += period_ns_;
    const std::int64_t now = now_ns();
    if (next_ns_ < now) next_ns_ = now;  // late: take it now, do not catch up in a burst
    lx::MonotonicClock().sleep_until_ns(next_ns_);
    f.stamp_ns = now_ns();
    f.sequence = sequence_++;
    f.colour = {pixels_.data(), kW, kH, 3, kW * 3};
    f.depth = {};
    return rt::FrameStatus::kOk;
  }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_;
  std::uint64_t sequence_ = 0;
  std::vector<std::uint8_t> pixels_;
};

struct PairingRun {
  int frames = 0;
  int paired = 0;
  int nearest = 0;   // paired with the nearest depth frame read (or one as near)
  int pairable = 0;  // frames with a depth frame within the bound (the reference's count)
  double worst_depth_interval_ms = 0.0;    // the depth stream's own longest gap
  std::uint64_t depth_frames_dropped = 0;  // V4L2 sequence numbers never read
  double elapsed_s = 0.0;
  cam::DepthPairingStats stats;
};

PairingRun pair(double depth_fps, double colour_fps, double max_skew_ms, int frames) {
  lx::V4l2DepthOptions o;
  o.device = "/dev/video0";
  o.width_px = kW;
  o.height_px = kH;
  o.fps = depth_fps;
  auto depth = std::make_unique<VividDepth>(o);
  VividDepth* d = depth.get();
  EXPECT_TRUE(d->capture().open()) << d->capture().error();
  cam::DepthPairingConfig pc;
  pc.width_px = kW;
  pc.height_px = kH;
  pc.depth_unit_m = 0.001;
  pc.max_skew_ns = static_cast<std::int64_t>(max_skew_ms * 1e6);
  pc.wait_ms = static_cast<int>(1.5 * 1000.0 / depth_fps) + 1;
  cam::DepthPairingSource source(
      std::make_unique<PacedColour>(static_cast<std::int64_t>(1e9 / colour_fps)), std::move(depth),
      pc);
  PairingRun r;
  struct Out {
    std::int64_t colour_ns;
    std::int64_t skew_ns;
    bool paired;
  };
  std::vector<Out> outs;
  const std::int64_t t0 = now_ns();
  for (int i = 0; i < frames; ++i) {
    rt::RgbdFrame f;
    EXPECT_EQ(source.try_next(f), rt::FrameStatus::kOk);
    if (f.depth.data != nullptr) {
      // The copy is vivid's pattern: the first bar (75 % white) brighter than the last (black).
      const std::uint16_t* row = f.depth.data + static_cast<std::ptrdiff_t>(kW) * (kH * 3 / 4);
      EXPECT_GT(row[kW / 16], row[kW * 15 / 16]) << "frame " << i;
      EXPECT_EQ(f.depth.width, kW);
    }
    outs.push_back({f.stamp_ns, source.stats().last_skew_ns, f.depth.data != nullptr});
  }
  r.elapsed_s = static_cast<double>(now_ns() - t0) / 1e9;
  r.frames = frames;
  r.stats = source.stats();
  // The reference: the nearest of every depth frame the stream delivered during the run.
  for (const Out& out : outs) {
    std::int64_t best = -1;
    for (std::int64_t s : d->stamps) {
      const std::int64_t dist = s > out.colour_ns ? s - out.colour_ns : out.colour_ns - s;
      if (best < 0 || dist < best) best = dist;
    }
    if (best >= 0 && best <= pc.max_skew_ns) ++r.pairable;
    if (out.paired) {
      ++r.paired;
      const std::int64_t got = out.skew_ns < 0 ? -out.skew_ns : out.skew_ns;
      if (got <= best) ++r.nearest;
      EXPECT_LE(got, pc.max_skew_ns);
    } else {
      EXPECT_GT(best, pc.max_skew_ns) << "a depth frame within the bound was not paired";
    }
  }
  for (std::size_t i = 1; i < d->stamps.size(); ++i) {
    r.worst_depth_interval_ms = std::max(
        r.worst_depth_interval_ms, static_cast<double>(d->stamps[i] - d->stamps[i - 1]) / 1e6);
    if (d->sequences[i] > d->sequences[i - 1] + 1) {
      r.depth_frames_dropped += d->sequences[i] - d->sequences[i - 1] - 1;
    }
  }
  return r;
}

TEST(V4l2PairingOnVivid, SameRateStreamsPairEveryFrameWithTheNearest) {
  const int frames = static_cast<int>(labmm::test::case_count(50));
  // Half a frame (20 ms) plus room for the two streams' jitter: every frame has a partner even
  // when their phases are half a frame apart.
  const PairingRun r = pair(25.0, 25.0, 24.0, frames);
  std::printf(
      "pairing 25/25 fps: %d of %d paired (%d had a partner), %d nearest, max |skew| %.2f ms, "
      "%llu waits, %.2f s for %d frames; depth stream: longest interval %.1f ms, %llu dropped\n",
      r.paired, r.frames, r.pairable, r.nearest, static_cast<double>(r.stats.max_abs_skew_ns) / 1e6,
      static_cast<unsigned long long>(r.stats.waits), r.elapsed_s, r.frames,
      r.worst_depth_interval_ms, static_cast<unsigned long long>(r.depth_frames_dropped));
  EXPECT_EQ(r.paired, r.pairable);  // the per-frame checks above say which one was wrong
  EXPECT_EQ(r.nearest, r.paired);
  // Not vacuous: at equal rates nearly every frame has a partner (a gap of vivid's stream in the
  // guest costs the frames inside it; the CI machine saw 2 of 60).
  EXPECT_GE(r.pairable * 5, r.frames * 4);
  // Waiting for a nearer depth frame never holds the colour stream back by a frame.
  EXPECT_LT(r.elapsed_s, r.frames / 25.0 * 1.25);
}

TEST(V4l2PairingOnVivid, ASlowerDepthStreamLeavesFramesWithoutDepthButNeverAStalePair) {
  const PairingRun r = pair(5.0, 25.0, 10.0, 40);  // depth every 200 ms, colour every 40 ms
  std::printf("pairing 5/25 fps within 10 ms: %d of %d paired, %d nearest\n", r.paired, r.frames,
              r.nearest);
  EXPECT_LT(r.paired, r.frames);
  EXPECT_EQ(r.nearest, r.paired);
  EXPECT_EQ(static_cast<std::uint64_t>(r.frames - r.paired), r.stats.unpaired);
}

}  // namespace
