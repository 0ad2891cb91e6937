// DepthPairingSource on scripted streams below the V4L2 layer: a colour source and a depth
// stream on one simulated clock, each frame arriving some latency after its stamp. The pairing
// must give every colour frame the depth frame nearest in time (waiting for a later one only
// when it can be nearer), no depth beyond the skew bound, and never allocate per frame.
#include <gtest/gtest.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "labmm/drivers/camera/depth_pairing_source.hpp"
#include "labmm/test/counting_allocator.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace cam = labmm::drivers::camera;
namespace rt = labmm::core::runtime;

constexpr int kW = 8;
constexpr int kH = 4;
constexpr std::int64_t kMs = 1'000'000;

// The time both fakes agree on: "now" is when the colour frame being handled was delivered.
struct SimTime {
  std::int64_t now_ns = 0;
  std::int64_t waited_ns = 0;
};

struct ScriptedDepth {
  std::int64_t stamp_ns;
  std::int64_t arrival_ns;
  std::uint16_t value;  // every pixel, so the test sees which frame was chosen
  int width = kW;
};

class FakeDepth final : public cam::DepthStream {
 public:
  FakeDepth(SimTime& t, std::deque<ScriptedDepth> frames, int height = kH)
      : t_(t), frames_(std::move(frames)), height_(height) {
    pixels_.resize(static_cast<std::size_t>(kW * 2 * kH));
  }
  cam::DepthStatus next(cam::DepthFrame16& f, int timeout_ms) override {
    ++calls;
    if (fail) return cam::DepthStatus::kError;
    if (frames_.empty()) {
      t_.waited_ns += timeout_ms * kMs;
      return cam::DepthStatus::kTimeout;
    }
    const ScriptedDepth& s = frames_.front();
    if (s.arrival_ns > t_.now_ns + timeout_ms * kMs) {
      t_.now_ns += timeout_ms * kMs;
      t_.waited_ns += timeout_ms * kMs;
      return cam::DepthStatus::kTimeout;
    }
    if (s.arrival_ns > t_.now_ns) {  // it comes during the wait
      t_.waited_ns += s.arrival_ns - t_.now_ns;
      t_.now_ns = s.arrival_ns;
    }
    for (auto& p : pixels_) p = s.value;
    // Rows padded to twice the width: the copy must honour the stride.
    f.image = {pixels_.data(), s.width, height_, kW * 2 * 2, 0.001};
    f.stamp_ns = s.stamp_ns;
    f.sequence = s.value;
    frames_.pop_front();
    return cam::DepthStatus::kOk;
  }
  int calls = 0;
  bool fail = false;

 private:
  SimTime& t_;
  std::deque<ScriptedDepth> frames_;
  int height_;
  std::vector<std::uint16_t> pixels_;
};

class FakeColour final : public rt::RgbdSource {
 public:
  FakeColour(SimTime& t, std::vector<std::int64_t> stamps_ns, std::int64_t latency_ns)
      : t_(t), stamps_(std::move(stamps_ns)), latency_ns_(latency_ns) {
    pixels_.resize(static_cast<std::size_t>(kW * kH * 3), 0x80);
  }
  rt::FrameStatus try_next(rt::RgbdFrame& f) override {
    if (i_ >= stamps_.size()) return rt::FrameStatus::kEndOfStream;
    f.stamp_ns = stamps_[i_];
    f.sequence = i_;
    f.colour = {pixels_.data(), kW, kH, 3, kW * 3};
    f.depth = {};
    const std::int64_t arrival = stamps_[i_] + latency_ns_;
    if (arrival > t_.now_ns) t_.now_ns = arrival;
    ++i_;
    return rt::FrameStatus::kOk;
  }

 private:
  SimTime& t_;
  std::vector<std::int64_t> stamps_;
  std::int64_t latency_ns_;
  std::size_t i_ = 0;
  std::vector<std::uint8_t> pixels_;
};

struct Rig {
  SimTime t;
  FakeDepth* depth = nullptr;
  std::unique_ptr<cam::DepthPairingSource> source;
};

std::unique_ptr<Rig> make_rig(std::vector<std::int64_t> colour_ms, std::deque<ScriptedDepth> d,
                              std::int64_t max_skew_ms = 16, std::int64_t colour_latency_ms = 5) {
  auto rig = std::make_unique<Rig>();
  auto depth = std::make_unique<FakeDepth>(rig->t, std::move(d));
  rig->depth = depth.get();
  for (auto& c : colour_ms) c *= kMs;
  cam::DepthPairingConfig cfg;
  cfg.width_px = kW;
  cfg.height_px = kH;
  cfg.depth_unit_m = 0.00025;
  cfg.max_skew_ns = max_skew_ms * kMs;
  cfg.wait_ms = 50;
  rig->source = std::make_unique<cam::DepthPairingSource>(
      std::make_unique<FakeColour>(rig->t, std::move(colour_ms), colour_latency_ms * kMs),
      std::move(depth), cfg);
  return rig;
}

ScriptedDepth at(std::int64_t stamp_ms, std::int64_t latency_ms, std::uint16_t value) {
  return {stamp_ms * kMs, (stamp_ms + latency_ms) * kMs, value};
}

TEST(DepthPairing, TakesTheNearestDepthFrameHeld) {
  auto rig = make_rig({103}, {at(90, 2, 1), at(100, 2, 2), at(106, 2, 3)});
  rt::RgbdFrame f;
  ASSERT_EQ(rig->source->try_next(f), rt::FrameStatus::kOk);
  ASSERT_NE(f.depth.data, nullptr);
  EXPECT_EQ(f.depth.data[0], 2);  // 100 is 3 ms away, 106 is 3 ms too: the first nearest
  EXPECT_EQ(f.depth.data[kW * kH - 1], 2);
  EXPECT_EQ(f.depth.width, kW);
  EXPECT_EQ(f.depth.height, kH);
  EXPECT_EQ(f.depth.stride_bytes, kW * 2);
  EXPECT_DOUBLE_EQ(f.depth.depth_unit_m, 0.00025);
  EXPECT_EQ(rig->source->stats().paired, 1u);
  EXPECT_EQ(rig->source->stats().last_skew_ns, -3 * kMs);
  EXPECT_EQ(rig->source->stats().waits, 0u);  // 106 is after the colour frame: nothing nearer
}

TEST(DepthPairing, WaitsForALaterFrameThatIsNearer) {
  // Depth every 33 ms; the one stamped 113 is delivered 30 ms later, after the colour frame at
  // 100 (delivered at 105). Held: 47 and 80 (20 ms behind, past half a period): worth waiting.
  auto rig = make_rig({100}, {at(47, 2, 1), at(80, 2, 2), at(113, 30, 3)});
  rt::RgbdFrame f;
  ASSERT_EQ(rig->source->try_next(f), rt::FrameStatus::kOk);
  ASSERT_NE(f.depth.data, nullptr);
  EXPECT_EQ(f.depth.data[0], 3);
  EXPECT_EQ(rig->source->stats().waits, 1u);
  EXPECT_EQ(rig->source->stats().last_skew_ns, 13 * kMs);
  EXPECT_EQ(rig->t.waited_ns, 38 * kMs);  // until 143, when it arrived; no longer
}

TEST(DepthPairing, DoesNotWaitWhenTheNextFrameCannotBeNearer) {
  // Held 67 and 100; colour at 105: the next depth (about 133) is 28 ms away, 100 only 5.
  auto rig = make_rig({105}, {at(67, 2, 1), at(100, 2, 2), at(133, 2, 3)});
  rt::RgbdFrame f;
  ASSERT_EQ(rig->source->try_next(f), rt::FrameStatus::kOk);
  ASSERT_NE(f.depth.data, nullptr);
  EXPECT_EQ(f.depth.data[0], 2);
  EXPECT_EQ(rig->source->stats().waits, 0u);
  EXPECT_EQ(rig->t.waited_ns, 0);
}

TEST(DepthPairing, NoDepthBeyondTheSkewBound) {
  // Depth at 50 and 83 only, then the stream stalls; colour at 110 (27 ms from 83).
  auto rig = make_rig({110}, {at(50, 2, 1), at(83, 2, 2)});
  rt::RgbdFrame f;
  ASSERT_EQ(rig->source->try_next(f), rt::FrameStatus::kOk);
  EXPECT_EQ(f.depth.data, nullptr);
  EXPECT_EQ(f.colour.width, kW);  // the colour frame still goes out
  EXPECT_EQ(rig->source->stats().unpaired, 1u);
  EXPECT_EQ(rig->source->stats().paired, 0u);
  // The next one (116) could have been within 16 ms: it waited, once, and gave up.
  EXPECT_EQ(rig->source->stats().waits, 1u);
  EXPECT_EQ(rig->source->stats().wait_timeouts, 1u);
}

TEST(DepthPairing, AStalledDepthStreamCostsOneWaitNotOnePerFrame) {
  // Two depth frames, then nothing for the rest of the run.
  std::vector<std::int64_t> colour;
  for (int i = 0; i < 10; ++i) colour.push_back(100 + 33 * i);
  auto rig = make_rig(colour, {at(67, 2, 1), at(100, 2, 2)});
  for (int i = 0; i < 10; ++i) {
    rt::RgbdFrame f;
    ASSERT_EQ(rig->source->try_next(f), rt::FrameStatus::kOk);
  }
  EXPECT_EQ(rig->source->stats().waits, 1u);
  EXPECT_EQ(rig->source->stats().wait_timeouts, 1u);
  EXPECT_EQ(rig->t.waited_ns, 50 * kMs);       // one wait_ms
  EXPECT_EQ(rig->source->stats().paired, 1u);  // only the first colour frame has a partner
}

TEST(DepthPairing, DepthOfAnotherSizeIsDroppedAndCounted) {
  std::deque<ScriptedDepth> d{at(100, 2, 1)};
  d.front().width = kW / 2;
  auto rig = make_rig({101}, d);
  rt::RgbdFrame f;
  ASSERT_EQ(rig->source->try_next(f), rt::FrameStatus::kOk);
  EXPECT_EQ(f.depth.data, nullptr);
  EXPECT_EQ(rig->source->stats().wrong_size, 1u);
}

TEST(DepthPairing, ADepthFailureIsAnErrorAndTheColourStatusPassesThrough) {
  auto rig = make_rig({100}, {at(99, 1, 1)});
  rig->depth->fail = true;
  rt::RgbdFrame f;
  EXPECT_EQ(rig->source->try_next(f), rt::FrameStatus::kError);
  rig->depth->fail = false;
  EXPECT_EQ(rig->source->try_next(f), rt::FrameStatus::kEndOfStream);
}

// Two free-running streams of random rates, phases, jitter and latencies. The reference answer
// is the nearest depth frame over the whole depth sequence (the source may only see the ones
// delivered so far, plus what it waits for): the pairing must find it whenever it is within
// the bound, and hand out no depth otherwise.
TEST(DepthPairing, RandomStreamsGetTheNearestFrameOverall) {
  std::uint64_t state = labmm::test::seed() * 0x9E3779B97F4A7C15ull + 1;
  const auto next_u = [&state] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  const auto uniform = [&](std::int64_t lo, std::int64_t hi) {
    return lo + static_cast<std::int64_t>(next_u() % static_cast<std::uint64_t>(hi - lo + 1));
  };
  const int cases = static_cast<int>(labmm::test::case_count(300));
  std::uint64_t paired_total = 0, frames_total = 0;
  for (int c = 0; c < cases; ++c) {
    const std::int64_t colour_period = uniform(28, 40);
    const std::int64_t depth_period = uniform(28, 40);
    const std::int64_t skew_ms = uniform(5, 25);
    const std::int64_t depth_latency = uniform(1, 30);
    std::vector<std::int64_t> colour;
    std::deque<ScriptedDepth> depth;
    std::vector<std::int64_t> depth_stamps;
    for (int i = 0; i < 30; ++i) colour.push_back(200 + i * colour_period + uniform(0, 2));
    const std::int64_t phase = uniform(0, depth_period);
    for (int i = 0; i < 40; ++i) {
      const std::int64_t s = 150 + phase + i * depth_period + uniform(0, 2);
      depth.push_back(at(s, depth_latency + uniform(0, 3), static_cast<std::uint16_t>(i + 1)));
      depth_stamps.push_back(s);
    }
    auto rig = make_rig(colour, depth, skew_ms, uniform(1, 10));
    for (std::size_t i = 0; i < colour.size(); ++i) {
      rt::RgbdFrame f;
      ASSERT_EQ(rig->source->try_next(f), rt::FrameStatus::kOk);
      std::int64_t best = -1, best_d = 0;
      for (std::size_t k = 0; k < depth_stamps.size(); ++k) {
        const std::int64_t d = std::abs(depth_stamps[k] - colour[i]);
        if (best < 0 || d < best_d) best = static_cast<std::int64_t>(k), best_d = d;
      }
      ++frames_total;
      if (best_d <= skew_ms) {
        ASSERT_NE(f.depth.data, nullptr)
            << "case " << c << " frame " << i << ": colour at " << colour[i] << " ms, nearest "
            << depth_stamps[static_cast<std::size_t>(best)] << " ms (skew bound " << skew_ms
            << " ms, depth period " << depth_period << ", latency " << depth_latency << ")";
        // The nearest, or one as near (a tie).
        const std::int64_t got = depth_stamps[static_cast<std::size_t>(f.depth.data[0] - 1)];
        EXPECT_EQ(std::abs(got - colour[i]), best_d) << "case " << c << " frame " << i;
        ++paired_total;
      } else {
        EXPECT_EQ(f.depth.data, nullptr) << "case " << c << " frame " << i;
      }
    }
  }
  std::printf("paired %llu of %llu colour frames\n", static_cast<unsigned long long>(paired_total),
              static_cast<unsigned long long>(frames_total));
  EXPECT_GT(paired_total, frames_total / 4);  // the generator does produce pairs
}

// With a registration the depth frames have the depth camera's size and come out in the colour
// camera's: here a depth camera of half the resolution on the same centre, so each depth pixel
// covers 2x2 colour pixels and a constant depth stays constant.
TEST(DepthPairing, ARegisteredFrameHasTheColourSize) {
  SimTime t;
  std::deque<ScriptedDepth> d{at(100, 2, 700)};
  d.front().width = kW / 2;
  auto depth = std::make_unique<FakeDepth>(t, d, kH / 2);
  cam::DepthPairingConfig cfg;
  cfg.width_px = kW / 2;
  cfg.height_px = kH / 2;
  cfg.depth_unit_m = 0.001;
  cam::DepthRegistrationConfig rc;
  rc.depth_width_px = kW / 2;
  rc.depth_height_px = kH / 2;
  rc.depth_intrinsics = {5.0, 5.0, kW / 4.0 - 0.5, kH / 4.0 - 0.5};
  rc.colour_width_px = kW;
  rc.colour_height_px = kH;
  rc.colour_intrinsics = {10.0, 10.0, kW / 2.0 - 0.5, kH / 2.0 - 0.5};
  cam::DepthPairingSource source(
      std::make_unique<FakeColour>(t, std::vector<std::int64_t>{101 * kMs}, 5 * kMs),
      std::move(depth), cfg, std::make_unique<cam::DepthRegistration>(rc));
  rt::RgbdFrame f;
  ASSERT_EQ(source.try_next(f), rt::FrameStatus::kOk);
  ASSERT_NE(f.depth.data, nullptr);
  EXPECT_EQ(f.depth.width, kW);
  EXPECT_EQ(f.depth.height, kH);
  for (int i = 0; i < kW * kH; ++i) EXPECT_EQ(f.depth.data[i], 700) << i;
}

TEST(DepthPairing, TryNextDoesNotAllocate) {
  std::vector<std::int64_t> colour;
  std::deque<ScriptedDepth> depth;
  for (int i = 0; i < 50; ++i) {
    colour.push_back(100 + 33 * i);
    depth.push_back(at(95 + 33 * i, 3, static_cast<std::uint16_t>(i + 1)));
  }
  auto rig = make_rig(colour, depth);
  rt::RgbdFrame f;
  ASSERT_EQ(rig->source->try_next(f), rt::FrameStatus::kOk);
  const auto before = labmm::test::allocation_count();
  for (int i = 1; i < 50; ++i) ASSERT_EQ(rig->source->try_next(f), rt::FrameStatus::kOk);
  EXPECT_EQ(labmm::test::allocation_count(), before);
  EXPECT_EQ(rig->source->stats().paired, 50u);
}

}  // namespace
