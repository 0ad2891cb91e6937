#pragma once
// LatestReader<T, H>: one reader's view of a Latest topic. It remembers the generation it last
// copied, so it can say whether the topic has news (updated()) and how many values it never saw
// (lost() for the last read, total_lost() since wiring) — PX4's uORB generation check.
// update() is PX4's Subscription::update: it copies only a value not seen before, so a caller
// never keeps its own "last generation" to tell a new value from the one it already has.
// A task keeps one as a member named after the topic; reading never blocks or allocates.
#include <cstdint>

#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/tick.hpp"

namespace labmm::core::runtime {

template <typename T, std::size_t H = 4>
class LatestReader {
 public:
  explicit LatestReader(const Latest<T, H>& topic) : topic_(&topic) {}

  // True if a value newer than the last one read has been published (ignores LET stamps).
  bool updated() const noexcept { return topic_->generation() > seen_; }

  // Copies the newest value. Returns true if a value was copied (new or not).
  bool read(T& out) noexcept { return account(topic_->read(out)); }

  // Logical execution time: copies the newest value visible at this release's frame, so the
  // result is the same whichever core ran first. Returns true if a value was copied.
  bool read(const Tick& tick, T& out) noexcept {
    return account(topic_->read_as_of(tick.frame, out));
  }

  // Copies the newest value only if it is one this reader has not copied before; true then.
  // `out` is left untouched when false (nothing published, or nothing new).
  bool update(T& out) noexcept {
    if (!updated()) return false;
    T value;
    const std::uint64_t before = seen_;
    if (!read(value) || seen_ == before) return false;
    out = value;
    return true;
  }

  // The same at this release's frame (LET): true only for a value visible at tick.frame that this
  // reader has not copied before. A value published but not yet visible is not new yet.
  bool update(const Tick& tick, T& out) noexcept {
    if (!updated()) return false;
    T value;
    const std::uint64_t before = seen_;
    if (!read(tick, value) || seen_ == before) return false;
    out = value;
    return true;
  }

  std::uint64_t generation() const noexcept { return seen_; }  // of the value last copied
  std::uint64_t lost() const noexcept { return lost_; }        // skipped by the last read
  std::uint64_t total_lost() const noexcept { return total_lost_; }
  // Reads that found only values too new to be visible: the history H was too short for how far
  // this reader lags its writer. Zero in a healthy system.
  std::uint64_t history_misses() const noexcept { return history_misses_; }

 private:
  bool account(const LatestRead& r) noexcept {
    if (r.history_exhausted) ++history_misses_;
    if (r.generation == 0) return false;
    lost_ = r.generation > seen_ ? r.generation - seen_ - 1 : 0;
    total_lost_ += lost_;
    if (r.generation > seen_) seen_ = r.generation;
    return true;
  }

  const Latest<T, H>* topic_;
  std::uint64_t seen_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t total_lost_ = 0;
  std::uint64_t history_misses_ = 0;
};

}  // namespace labmm::core::runtime
