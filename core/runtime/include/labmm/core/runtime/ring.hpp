#pragma once
// Ring<T, N>: a wait-free single-producer single-consumer queue with static storage.
//
// Exactly one thread calls try_push() and exactly one calls try_pop() (check it at wiring time
// with claim_writer()/claim_reader()). Neither ever blocks, allocates or locks, so both sides may
// run inside cyclic tasks.
//
// Why it is fast: head (consumer) and tail (producer) sit on their own cache lines, and each side
// keeps a private copy of the other side's index, refreshing it only when the ring looks full
// (producer) or empty (consumer). In steady state a push or a pop touches one shared cache line.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "labmm/core/runtime/topic.hpp"
#include "labmm/core/runtime/topic_log.hpp"

namespace labmm::core::runtime {

// 64 bytes on x86-64 and most ARMv8 cores; std::hardware_destructive_interference_size is not
// used because GCC warns that its value may differ between translation units.
inline constexpr std::size_t kCacheLineBytes = 64;

template <typename T, std::size_t N>
class Ring : public Topic {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "Ring capacity N must be a power of two");
  static_assert(std::is_nothrow_copy_assignable_v<T> && std::is_default_constructible_v<T>,
                "Ring holds default-constructible, nothrow-copyable values");

 public:
  explicit Ring(const char* name = "ring") : Topic(name) {}

  static constexpr std::size_t capacity() { return N; }

  // Producer side. Returns false (and changes nothing) when the ring is full.
  bool try_push(const T& value) noexcept {
    const std::uint64_t tail = tail_.value.load(std::memory_order_relaxed);
    if (tail - head_cache_ == N) {
      head_cache_ = head_.value.load(std::memory_order_acquire);
      if (tail - head_cache_ == N) return false;
    }
    slots_[tail & kMask] = value;
    tail_.value.store(tail + 1, std::memory_order_release);
    if (log_ != nullptr) log_->record(log_id_, 0, value);  // ring items: visible at once
    return true;
  }

  // Consumer side. Returns false (and leaves `out` untouched) when the ring is empty.
  bool try_pop(T& out) noexcept {
    const std::uint64_t head = head_.value.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.value.load(std::memory_order_acquire);
      if (head == tail_cache_) return false;
    }
    out = slots_[head & kMask];
    head_.value.store(head + 1, std::memory_order_release);
    return true;
  }

  // Either side: a snapshot that may be stale by the time it is used (for stats, not control).
  std::size_t size_approx() const noexcept {
    const std::uint64_t tail = tail_.value.load(std::memory_order_acquire);
    const std::uint64_t head = head_.value.load(std::memory_order_acquire);
    return static_cast<std::size_t>(tail - head);
  }

 private:
  static constexpr std::uint64_t kMask = N - 1;

  struct alignas(kCacheLineBytes) Index {
    std::atomic<std::uint64_t> value{0};
  };

  // Consumer-owned line: the index it publishes, then its private cache of the producer's.
  Index head_;
  alignas(kCacheLineBytes) std::uint64_t tail_cache_ = 0;
  // Producer-owned line.
  Index tail_;
  alignas(kCacheLineBytes) std::uint64_t head_cache_ = 0;
  alignas(kCacheLineBytes) std::array<T, N> slots_{};
};

}  // namespace labmm::core::runtime
