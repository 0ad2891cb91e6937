#pragma once
// Latest<T, H>: a latest-value mailbox (a seqlock per slot) with a generation counter and a short
// history of the last H values, each stamped with the frame from which it is visible.
//
// - One writer (claim_writer() at wiring time), any number of readers; nobody blocks, allocates
//   or locks. The writer never waits; a reader retries only if the writer overwrote the very slot
//   it was copying, which needs H publications during one copy.
// - generation() counts publications (0: nothing yet), so a reader can tell that a value is new
//   and how many it missed (LatestReader does the bookkeeping).
// - The stamp implements logical execution time: a task publishing in frame f with period p
//   stamps its value visible from frame f + p; a reader running frame g asks for the newest value
//   visible at g (read_as_of). Which value it gets then depends only on the frame numbers, not on
//   how the two cores interleave, provided the reader is fewer than H publications behind.
//   Writers outside the executive (driver threads) stamp 0: visible at once.
//
// T must be trivially copyable: it is copied word by word through atomics (release stores,
// acquire loads), the data-race-free way to write a seqlock in C++, so TSan checks it too.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "labmm/core/runtime/topic.hpp"
#include "labmm/core/runtime/topic_log.hpp"

namespace labmm::core::runtime {

// What a read found.
struct LatestRead {
  std::uint64_t generation = 0;    // of the value copied; 0 if nothing was copied
  bool history_exhausted = false;  // read_as_of: every value in the history was too new
};

template <typename T, std::size_t H = 4>
class Latest : public Topic {
  static_assert(std::is_trivially_copyable_v<T>, "topic payloads are trivially copyable");
  static_assert(H >= 1, "Latest keeps at least one value");

 public:
  explicit Latest(const char* name = "latest") : Topic(name) {}

  static constexpr std::size_t history() { return H; }

  // Writer only. visible_frame: the first frame whose readers may see this value (0: at once).
  void publish(const T& value, std::uint64_t visible_frame = 0) noexcept {
    const std::uint64_t g = written_ + 1;
    Slot& slot = slots_[(g - 1) % H];
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t seq = slot.seq.load(std::memory_order_relaxed);
    slot.seq.store(seq + 1, std::memory_order_relaxed);  // odd: a write is in progress
    // Release stores rather than a release fence: a reader that sees any of these words also sees
    // the odd sequence number, and TSan understands them (it does not model fences). On x86 and
    // ARMv8 (stlr) they cost about what relaxed stores do.
    for (std::size_t i = 0; i < kWords; ++i)
      slot.words[i].store(words[i], std::memory_order_release);
    slot.generation.store(g, std::memory_order_release);
    slot.visible_frame.store(visible_frame, std::memory_order_release);
    slot.seq.store(seq + 2, std::memory_order_release);
    written_ = g;
    generation_.store(g, std::memory_order_release);
    if (log_ != nullptr) log_->record(log_id_, visible_frame, value);  // the run hash
  }

  // Publications so far (0: none). Any thread.
  std::uint64_t generation() const noexcept { return generation_.load(std::memory_order_acquire); }

  // Copies the newest value. Any thread.
  LatestRead read(T& out) const noexcept {
    for (;;) {
      const std::uint64_t g = generation();
      if (g == 0) return {};
      Snapshot s;
      copy_slot(slots_[(g - 1) % H], s);
      if (s.generation == g) {
        std::memcpy(static_cast<void*>(&out), s.words.data(), sizeof(T));
        return {g, false};
      }
      // The writer lapped this slot while we looked: a newer value exists; take that instead.
    }
  }

  // Copies the newest value visible at `frame` (stamp <= frame). Any thread. Returns generation 0
  // if none is visible yet, with history_exhausted set if the history held only newer values.
  LatestRead read_as_of(std::uint64_t frame, T& out) const noexcept {
    const std::uint64_t newest = generation();
    for (std::uint64_t g = newest; g > 0 && newest - g < H; --g) {
      Snapshot s;
      copy_slot(slots_[(g - 1) % H], s);
      if (s.generation != g) return {0, true};  // overwritten: older values are gone too
      if (s.visible_frame <= frame) {
        std::memcpy(static_cast<void*>(&out), s.words.data(), sizeof(T));
        return {g, false};
      }
    }
    return {0, newest > H};
  }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

  struct Slot {
    std::atomic<std::uint64_t> seq{0};
    std::atomic<std::uint64_t> generation{0};
    std::atomic<std::uint64_t> visible_frame{0};
    std::array<std::atomic<std::uint64_t>, kWords> words{};
  };
  struct Snapshot {
    std::uint64_t generation = 0;
    std::uint64_t visible_frame = 0;
    std::array<std::uint64_t, kWords> words{};
  };

  static void copy_slot(const Slot& slot, Snapshot& s) noexcept {
    for (;;) {
      const std::uint64_t before = slot.seq.load(std::memory_order_acquire);
      if ((before & 1U) != 0)
        continue;  // the writer is mid-copy; it never waits, so neither do we long
      // Acquire loads keep the re-read of seq below after every word (no fence needed).
      s.generation = slot.generation.load(std::memory_order_acquire);
      s.visible_frame = slot.visible_frame.load(std::memory_order_acquire);
      for (std::size_t i = 0; i < kWords; ++i)
        s.words[i] = slot.words[i].load(std::memory_order_acquire);
      if (slot.seq.load(std::memory_order_relaxed) == before) return;
    }
  }

  std::atomic<std::uint64_t> generation_{0};
  std::uint64_t written_ = 0;  // writer-private copy of generation_
  std::array<Slot, H> slots_{};
};

}  // namespace labmm::core::runtime
