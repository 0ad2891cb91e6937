#pragma once
// TopicSpec / TopicRow: one line of a topic table, as data (the dataflow's counterpart of the
// task table's TaskSpec). Columns:
//   message   TopicRow<T>'s T: the payload type (trivially copyable, as Latest requires)
//   id        dense index 0..n-1; also the topic's place in the run hash
//   name      printed in errors and in the run hash's per-topic lanes (a string literal)
//   writer    the task id of the one writer, or kOutsideExecutive (an operator input)
//   readers   a bit per reading task id (readers(...)); kOutsideReader: a report reads it too
//   hashed    folded into the run hash (TopicLog) or not
#include <cstdint>
#include <type_traits>

namespace labmm::core::runtime {

// An endpoint that is no task of the table: a writer outside the executive (an operator's
// button, a signal handler), or, as a reader, the run's report and scorer.
inline constexpr std::uint16_t kOutsideExecutive = 0xFFFF;
inline constexpr std::uint16_t kNoWriter = 0xFFFE;
inline constexpr std::uint32_t kOutsideReader = 1u << 31;
// Task ids that fit the readers mask; bit 30 marks an id out of range, bit 31 the outside.
inline constexpr int kMaxTopicTableTasks = 30;
inline constexpr bool kHashed = true;
inline constexpr bool kNotHashed = false;

// The readers column: one bit per task id (kOutsideExecutive sets kOutsideReader).
template <typename... Ids>
constexpr std::uint32_t readers(Ids... ids) {
  std::uint32_t mask = 0;
  ((mask |= static_cast<std::uint16_t>(ids) == kOutsideExecutive
                ? kOutsideReader
                : (static_cast<std::uint16_t>(ids) < kMaxTopicTableTasks
                       ? 1u << static_cast<std::uint16_t>(ids)
                       : 1u << 30)),  // out of range: kept, so the check names the topic
   ...);
  return mask;
}

struct TopicSpec {
  std::uint16_t id = 0;
  const char* name = "";
  std::uint16_t writer = kNoWriter;
  std::uint32_t readers = 0;
  bool hashed = true;
};

// A row with its message type, so the type is a column of the same line.
template <typename T>
struct TopicRow : TopicSpec {
  static_assert(std::is_trivially_copyable_v<T>, "topic payloads are trivially copyable");
  using Message = T;
  constexpr TopicRow(std::uint16_t id_, const char* name_, std::uint16_t writer_,
                     std::uint32_t readers_, bool hashed_)
      : TopicSpec{id_, name_, writer_, readers_, hashed_} {}
};

}  // namespace labmm::core::runtime
