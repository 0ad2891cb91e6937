#include "labmm/drivers/camera/depth_pairing_source.hpp"

#include <cstring>
#include <utility>

namespace labmm::drivers::camera {

namespace rt = core::runtime;

namespace {

std::int64_t abs_ns(std::int64_t v) {
  return v < 0 ? -v : v;
}

}  // namespace

DepthPairingSource::DepthPairingSource(std::unique_ptr<rt::RgbdSource> colour,
                                       std::unique_ptr<DepthStream> depth,
                                       DepthPairingConfig config,
                                       std::unique_ptr<DepthRegistration> registration)
    : colour_(std::move(colour)),
      depth_(std::move(depth)),
      config_(config),
      registration_(std::move(registration)) {
  for (Slot& s : slots_) {
    s.pixels.resize(static_cast<std::size_t>(config_.width_px) *
                    static_cast<std::size_t>(config_.height_px));
  }
}

DepthStatus DepthPairingSource::pull(int timeout_ms) {
  DepthFrame16 in;
  const DepthStatus st = depth_->next(in, timeout_ms);
  if (st != DepthStatus::kOk) return st;
  ++stats_.depth_frames;
  stalled_ = false;
  const rt::DepthView16& image = in.image;
  if (image.data == nullptr || image.width != config_.width_px ||
      image.height != config_.height_px) {
    ++stats_.wrong_size;
    return DepthStatus::kOk;
  }
  Slot& slot = slots_[next_slot_];
  next_slot_ = (next_slot_ + 1) % kHistory;
  const std::size_t row = static_cast<std::size_t>(config_.width_px) * sizeof(std::uint16_t);
  for (int y = 0; y < config_.height_px; ++y) {
    std::memcpy(slot.pixels.data() + static_cast<std::size_t>(y * config_.width_px),
                reinterpret_cast<const std::uint8_t*>(image.data) +
                    static_cast<std::ptrdiff_t>(image.stride_bytes) * y,
                row);
  }
  slot.stamp_ns = in.stamp_ns + config_.depth_stamp_offset_ns;
  slot.used = true;
  if (!have_depth_ || slot.stamp_ns > newest_ns_) newest_ns_ = slot.stamp_ns;
  have_depth_ = true;
  // The depth period, averaged over the history (one interval alone carries all the jitter).
  std::int64_t oldest = newest_ns_;
  std::int64_t held = 0;
  for (const Slot& s : slots_) {
    if (!s.used) continue;
    ++held;
    if (s.stamp_ns < oldest) oldest = s.stamp_ns;
  }
  period_ns_ = held > 1 ? (newest_ns_ - oldest) / (held - 1) : 0;
  return DepthStatus::kOk;
}

bool DepthPairingSource::worth_waiting(std::int64_t colour_ns) const {
  // After a wait in vain, not again until the stream delivers: a stalled depth camera must not
  // slow every colour frame down by wait_ms.
  if (stalled_) return false;
  if (!have_depth_) return true;
  const std::int64_t behind = colour_ns - newest_ns_;
  if (behind <= 0) return false;  // a depth frame at or after the colour frame is held already
  if (period_ns_ <= 0) return true;
  // The next depth frame is expected one period after the newest: nearer only if the colour
  // frame lies past the midpoint, and of use only if it falls within the skew bound. An eighth
  // of a period of slack covers the streams' jitter (at worst it costs a wait).
  const std::int64_t slack = period_ns_ / 8;
  return 2 * behind + slack > period_ns_ &&
         newest_ns_ + period_ns_ - colour_ns <= config_.max_skew_ns + slack;
}

rt::FrameStatus DepthPairingSource::try_next(rt::RgbdFrame& frame) {
  const rt::FrameStatus st = colour_->try_next(frame);
  if (st != rt::FrameStatus::kOk) return st;
  ++stats_.colour_frames;
  const std::int64_t colour_ns = frame.stamp_ns;

  DepthStatus ds = DepthStatus::kOk;
  while ((ds = pull(0)) == DepthStatus::kOk) {
  }
  // Bounded: each wait either brings a frame (history is finite, and once one at or after the
  // colour frame is held the loop stops) or times out and ends the loop.
  for (std::size_t k = 0; ds != DepthStatus::kError && k < kHistory && worth_waiting(colour_ns);
       ++k) {
    ++stats_.waits;
    ds = pull(config_.wait_ms);
    if (ds == DepthStatus::kTimeout) {
      ++stats_.wait_timeouts;
      stalled_ = true;
    }
    if (ds != DepthStatus::kOk) break;
  }
  if (ds == DepthStatus::kError) return rt::FrameStatus::kError;

  const Slot* best = nullptr;
  for (const Slot& s : slots_) {
    if (s.used &&
        (best == nullptr || abs_ns(s.stamp_ns - colour_ns) < abs_ns(best->stamp_ns - colour_ns))) {
      best = &s;
    }
  }
  const int colour_w = registration_ ? registration_->config().colour_width_px : config_.width_px;
  const int colour_h = registration_ ? registration_->config().colour_height_px : config_.height_px;
  const bool aligned = frame.colour.width == colour_w && frame.colour.height == colour_h;
  if (!aligned || best == nullptr || abs_ns(best->stamp_ns - colour_ns) > config_.max_skew_ns) {
    ++stats_.unpaired;
    frame.depth = rt::DepthView16{};
    return rt::FrameStatus::kOk;
  }
  ++stats_.paired;
  stats_.last_skew_ns = best->stamp_ns - colour_ns;
  if (abs_ns(stats_.last_skew_ns) > stats_.max_abs_skew_ns) {
    stats_.max_abs_skew_ns = abs_ns(stats_.last_skew_ns);
  }
  rt::DepthView16 chosen{best->pixels.data(), config_.width_px, config_.height_px,
                         static_cast<std::int32_t>(config_.width_px * sizeof(std::uint16_t)),
                         config_.depth_unit_m};
  if (registration_) {
    const std::vector<std::uint16_t>& reg =
        registration_->register_depth(chosen, config_.depth_unit_m);
    chosen = {reg.data(), colour_w, colour_h,
              static_cast<std::int32_t>(colour_w * sizeof(std::uint16_t)), config_.depth_unit_m};
  }
  frame.depth = chosen;
  return rt::FrameStatus::kOk;
}

}  // namespace labmm::drivers::camera
