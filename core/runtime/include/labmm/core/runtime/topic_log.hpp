#pragma once
// TopicLog: the run hash of ARCHITECTURE.md. Attached to topics at wiring, it folds every message
// published on them — (topic id, visible frame, the message's fields) — into one 64-bit hash, in
// publication order. Same scenario and seed → same hash; any change in what was published, when it
// became visible, or in which order → another hash.
//
// Padding: messages are hashed field by field (messages/message_fields.hpp lists every field of
// every message), never as raw object bytes, because padding bytes of a struct are indeterminate
// (a message built on the stack carries whatever the stack held). Scalars are hashed by their
// exact object bytes (an int8 enum is one byte, a double eight), so the hash is a function of the
// values alone. A type with neither a field list nor unique object representations (a padded
// struct nobody described) is folded as "a message of this size" only: still ordered, never
// indeterminate.
//
// Threads: in kOrdered mode (the simulation's single-threaded VirtualExecutive) one chain is
// folded in publication order. Under the wall-clock executive two cores publish concurrently, so
// kPerTopic keeps one lane per topic, each written only by the topic's single writer (race-free by
// the one-writer rule), and hash() combines the lanes in topic-id order: per-topic order is kept,
// cross-core interleaving (which LET makes irrelevant to the values) is not.
//
// Recording is allocation-free and bounded (O(message size)); attach() is wiring-time only.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "labmm/core/runtime/messages/message_fields.hpp"
#include "labmm/core/runtime/topic.hpp"
#include "labmm/core/runtime/wiring_error.hpp"

namespace labmm::core::runtime {

// splitmix64's finaliser: a bijective 64-bit mix (every input bit affects every output bit).
constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Folds values field by field. Scalars by their object bytes, std::array element-wise, structs
// through their visit_fields() overload (found by argument-dependent lookup).
class FieldHasher {
 public:
  explicit FieldHasher(std::uint64_t seed) noexcept : h_(seed) {}

  template <typename U>
  void operator()(const U& v) noexcept {
    if constexpr (std::is_arithmetic_v<U> || std::is_enum_v<U>) {
      static_assert(sizeof(U) <= 8, "scalar fields fit a word");
      std::uint64_t w = 0;
      std::memcpy(&w, &v, sizeof(U));
      fold(w ^ (static_cast<std::uint64_t>(sizeof(U)) << 56));
    } else if constexpr (is_std_array<U>::value) {
      for (const auto& e : v) (*this)(e);
    } else {
      visit_fields(v, *this);
    }
  }
  void fold(std::uint64_t w) noexcept { h_ = mix64(h_ + w + 0x9E3779B97F4A7C15ull); }
  std::uint64_t value() const noexcept { return h_; }

 private:
  template <typename X>
  struct is_std_array : std::false_type {};
  template <typename X, std::size_t N>
  struct is_std_array<std::array<X, N>> : std::true_type {};

  std::uint64_t h_;
};

// True when a message type can be hashed by value: it has a field list, or it has no padding and
// no floating point (unique object representations).
template <typename T>
concept FieldHashable = requires(const T& t, FieldHasher& h) {
  visit_fields(t, h);
}
|| std::has_unique_object_representations_v<T>;

enum class TopicLogMode : std::uint8_t { kOrdered, kPerTopic };

class TopicLog {
 public:
  static constexpr std::size_t kMaxTopics = 64;

  explicit TopicLog(TopicLogMode mode = TopicLogMode::kOrdered) : mode_(mode) {}
  TopicLog(const TopicLog&) = delete;
  TopicLog& operator=(const TopicLog&) = delete;

  // Wiring only: gives the topic the next id (the order of attach() calls is part of the hash's
  // definition, so wire in a fixed order). Throws WiringError when full or already attached.
  void attach(Topic& topic);

  // Called by Latest::publish / Ring::try_push of an attached topic.
  template <typename T>
  void record(std::uint16_t topic_id, std::uint64_t visible_frame, const T& message) noexcept {
    FieldHasher h(mix64(0x6C61626D6D000000ull + topic_id));
    h.fold(visible_frame);
    if constexpr (requires(const T& t, FieldHasher& fh) { visit_fields(t, fh); }) {
      visit_fields(message, h);
    } else if constexpr (std::has_unique_object_representations_v<T>) {
      std::array<std::uint64_t, (sizeof(T) + 7) / 8> words{};
      std::memcpy(words.data(), &message, sizeof(T));
      for (const std::uint64_t w : words) h.fold(w);
    } else {
      h.fold(0xDEADull << 32 | sizeof(T));  // opaque: counted, not read (see the header)
    }
    const std::uint64_t m = h.value();
    Lane& lane = lanes_[topic_id];
    lane.hash = mix64(lane.hash + m);
    ++lane.count;
    if (mode_ == TopicLogMode::kOrdered) {
      chain_ = mix64(chain_ ^ m) + 0x2545F4914F6CDD1Dull;
      ++messages_;
    }
  }

  // The run hash so far.
  std::uint64_t hash() const noexcept;
  // 16 lower-case hex digits of hash().
  std::string hex() const;
  static std::string to_hex(std::uint64_t value);

  std::size_t topic_count() const noexcept { return count_; }
  const char* topic_name(std::size_t id) const noexcept { return names_[id]; }
  std::uint64_t topic_hash(std::size_t id) const noexcept { return lanes_[id].hash; }
  std::uint64_t topic_messages(std::size_t id) const noexcept { return lanes_[id].count; }
  // Messages folded into the ordered chain (kOrdered), or the sum over lanes.
  std::uint64_t messages() const noexcept;
  TopicLogMode mode() const noexcept { return mode_; }

 private:
  struct Lane {
    std::uint64_t hash = 0;
    std::uint64_t count = 0;
  };
  TopicLogMode mode_;
  std::size_t count_ = 0;
  std::array<const char*, kMaxTopics> names_{};
  std::array<Lane, kMaxTopics> lanes_{};
  std::uint64_t chain_ = 0x243F6A8885A308D3ull;  // π's first hex digits: a non-zero start
  std::uint64_t messages_ = 0;
};

}  // namespace labmm::core::runtime
