#pragma once
// LogHistogram: fixed-size log-linear histogram of non-negative nanosecond values (HdrHistogram's
// layout, 32 linear sub-buckets per power of two, so any percentile is within ~3 % of the truth).
// Recording is O(1), never allocates and never fails; it is what keeps per-task stats (p99
// response, release jitter) legal inside the cyclic path.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace labmm::core::runtime {

class LogHistogram {
 public:
  static constexpr int kSubBits = 5;
  static constexpr std::int64_t kSub = std::int64_t{1} << kSubBits;
  static constexpr int kMaxBits = 40;  // values up to ~18 minutes in ns; larger ones clamp
  static constexpr std::size_t kBuckets = static_cast<std::size_t>((kMaxBits - kSubBits + 1) * kSub);

  void add(std::int64_t value_ns) noexcept {
    if (value_ns < 0) value_ns = 0;
    ++counts_[index_of(value_ns)];
    ++count_;
    if (value_ns > max_) max_ = value_ns;
  }

  std::uint64_t count() const noexcept { return count_; }
  std::int64_t max() const noexcept { return max_; }

  // The smallest recorded bucket edge at or above fraction q (0..1] of the values, clamped to the
  // largest value seen (so p100 is exact). 0 when empty.
  std::int64_t percentile(double q) const noexcept {
    if (count_ == 0) return 0;
    const double wanted = q * static_cast<double>(count_);
    std::uint64_t rank = static_cast<std::uint64_t>(wanted);
    if (static_cast<double>(rank) < wanted) ++rank;
    if (rank == 0) rank = 1;
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBuckets; ++i) {
      seen += counts_[i];
      if (seen >= rank) {
        const std::int64_t upper = upper_edge(i);
        return upper < max_ ? upper : max_;
      }
    }
    return max_;
  }

  void reset() noexcept {
    counts_.fill(0);
    count_ = 0;
    max_ = 0;
  }

  static std::size_t index_of(std::int64_t v) noexcept {
    const auto u = static_cast<std::uint64_t>(v);
    if (u < static_cast<std::uint64_t>(kSub)) return static_cast<std::size_t>(u);
    int top = std::bit_width(u) - 1;  // >= kSubBits
    if (top >= kMaxBits) return kBuckets - 1;
    const int shift = top - kSubBits;
    return static_cast<std::size_t>((shift + 1) * kSub + static_cast<std::int64_t>(u >> shift) - kSub);
  }

  static std::int64_t upper_edge(std::size_t index) noexcept {
    const auto block = static_cast<std::int64_t>(index) / kSub;
    const auto sub = static_cast<std::int64_t>(index) % kSub;
    if (block == 0) return sub;
    const int shift = static_cast<int>(block - 1);
    return ((kSub + sub) << shift) + (std::int64_t{1} << shift) - 1;
  }

 private:
  std::array<std::uint32_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ = 0;
};

}  // namespace labmm::core::runtime
