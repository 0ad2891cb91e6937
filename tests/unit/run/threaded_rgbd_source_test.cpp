// ThreadedRgbdSource passes the device's stamp and sequence through (the object's velocity on the
// robot is computed from exposure times), and stamps only a frame that came without one.
#include "commands/threaded_rgbd_source.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

namespace {

namespace rt = labmm::core::runtime;

constexpr int kWidth = 8;
constexpr int kHeight = 6;
// Long enough that the polling reader takes every frame on a loaded machine; frames it still
// misses are matched by sequence, not position.
constexpr std::int64_t kPeriodNs = 40'000'000;

// Frames with the stamps and sequence numbers a device would give (a gap in the sequence is a
// frame the device dropped), then the end of the stream.
class StampedSource final : public rt::RgbdSource {
 public:
  StampedSource(std::vector<std::int64_t> stamps, std::vector<std::uint64_t> sequences)
      : stamps_(std::move(stamps)),
        sequences_(std::move(sequences)),
        colour_(kWidth * kHeight * 3) {}
  rt::FrameStatus try_next(rt::RgbdFrame& frame) override {
    if (next_ >= stamps_.size()) return rt::FrameStatus::kEndOfStream;
    frame = rt::RgbdFrame{};
    frame.stamp_ns = stamps_[next_];
    frame.sequence = sequences_[next_];
    frame.colour = {colour_.data(), kWidth, kHeight, 3, kWidth * 3};
    ++next_;
    return rt::FrameStatus::kOk;
  }

 private:
  std::vector<std::int64_t> stamps_;
  std::vector<std::uint64_t> sequences_;
  std::vector<std::uint8_t> colour_;
  std::size_t next_ = 0;
};

class FixedClock final : public rt::Clock {
 public:
  std::int64_t now_ns() const override { return 777'000'000'000; }
  void sleep_until_ns(std::int64_t) override {}
};

// Takes every frame the source publishes (the reader polls far faster than the frame period).
std::vector<rt::RgbdFrame> drain(labmm::firmware::ThreadedRgbdSource& src, std::size_t want) {
  std::vector<rt::RgbdFrame> got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (got.size() < want && std::chrono::steady_clock::now() < deadline) {
    rt::RgbdFrame f;
    const rt::FrameStatus st = src.try_next(f);
    if (st == rt::FrameStatus::kOk) got.push_back(f);
    if (st == rt::FrameStatus::kEndOfStream) break;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  return got;
}

TEST(ThreadedRgbdSource, KeepsTheDevicesStampsAndSequence) {
  // Stamps 33 ms apart from an arbitrary origin, and a device that dropped frame 3.
  const std::vector<std::int64_t> stamps{5'000'000'000, 5'033'000'000, 5'066'000'000,
                                         5'133'000'000};
  const std::vector<std::uint64_t> sequences{1, 2, 3, 5};
  FixedClock clock;
  labmm::firmware::ThreadedRgbdSource src(std::make_unique<StampedSource>(stamps, sequences), clock,
                                          kPeriodNs, kWidth, kHeight);
  const std::vector<rt::RgbdFrame> got = drain(src, stamps.size());
  ASSERT_EQ(got.size(), stamps.size())
      << "published " << src.frames_published() << ", dropped " << src.frames_dropped();
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].stamp_ns, stamps[i]) << "frame " << i;
    EXPECT_EQ(got[i].sequence, sequences[i]) << "frame " << i;
    EXPECT_EQ(got[i].colour.width, kWidth);
  }
}

TEST(ThreadedRgbdSource, StampsOnlyAFrameThatCameWithoutOne) {
  FixedClock clock;
  labmm::firmware::ThreadedRgbdSource src(
      std::make_unique<StampedSource>(std::vector<std::int64_t>{0, 9'000'000'000},
                                      std::vector<std::uint64_t>{4, 5}),
      clock, kPeriodNs, kWidth, kHeight);
  const std::vector<rt::RgbdFrame> got = drain(src, 2);
  ASSERT_FALSE(got.empty());
  for (const rt::RgbdFrame& f : got) {
    ASSERT_TRUE(f.sequence == 4 || f.sequence == 5) << f.sequence;
    EXPECT_EQ(f.stamp_ns, f.sequence == 4 ? clock.now_ns() : 9'000'000'000) << f.sequence;
  }
}

}  // namespace
