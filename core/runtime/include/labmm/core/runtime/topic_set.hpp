#pragma once
// TopicSet: the topics of a topic table, created from its rows (a std::tuple of TopicRow<T>, so
// each row carries its message type), with the table's checks (TopicTable) on every side a task
// takes. A wiring holds one TopicSet and hands each task its sides:
//   out<kArmStateTopic>(kArmTask)   the topic to write (claims the table's writer side)
//   in<kArmStateTopic>(kMissionTask) the topic to read (claims a listed reader side)
// Any side the table does not list is refused with a WiringError naming the topic, so the
// table is the whole dataflow. attach_hashed() attaches the rows marked hashed to the run hash
// in id order; check_complete() ends the wiring.
#include <array>
#include <cstddef>
#include <memory>
#include <tuple>
#include <utility>

#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/topic_log.hpp"
#include "labmm/core/runtime/topic_spec.hpp"
#include "labmm/core/runtime/topic_table.hpp"

namespace labmm::core::runtime {

// The rows' specs as an array (the untyped part of the table).
template <typename... T>
constexpr std::array<TopicSpec, sizeof...(T)> topic_specs(const std::tuple<TopicRow<T>...>& rows) {
  return std::apply([](const auto&... r) { return std::array<TopicSpec, sizeof...(T)>{r...}; },
                    rows);
}

template <typename Rows>
class TopicSet;

template <typename... T>
class TopicSet<std::tuple<TopicRow<T>...>> {
 public:
  static constexpr std::size_t kCount = sizeof...(T);
  using Rows = std::tuple<TopicRow<T>...>;
  template <std::size_t I>
  using Message = typename std::tuple_element_t<I, Rows>::Message;

  TopicSet(const Rows& rows, const TaskTable& tasks)
      : specs_(topic_specs(rows)),
        table_(specs_, tasks),
        topics_(make(std::index_sequence_for<T...>{})),
        by_id_(pointers(std::index_sequence_for<T...>{})) {}
  TopicSet(const TopicSet&) = delete;
  TopicSet& operator=(const TopicSet&) = delete;

  template <std::size_t I>
  Latest<Message<I>>& out(std::uint16_t task) {
    table_.claim_writer(I, task);
    return std::get<I>(*topics_);
  }
  template <std::size_t I>
  const Latest<Message<I>>& in(std::uint16_t task) {
    table_.claim_reader(I, task);
    return std::get<I>(*topics_);
  }

  // Attaches every hashed topic to `log`, in id order (the order is part of the hash).
  void attach_hashed(TopicLog& log) {
    for (std::size_t i = 0; i < kCount; ++i) {
      if (specs_[i].hashed) log.attach(*by_id_[i]);
    }
  }
  void check_complete() const { table_.check_complete(by_id_); }

  const TopicTable& table() const { return table_; }
  Topic& topic(std::size_t id) { return *by_id_[id]; }

 private:
  using Storage = std::tuple<Latest<T>...>;
  template <std::size_t... I>
  std::unique_ptr<Storage> make(std::index_sequence<I...>) const {
    return std::make_unique<Storage>(specs_[I].name...);
  }
  template <std::size_t... I>
  std::array<Topic*, kCount> pointers(std::index_sequence<I...>) const {
    return {&std::get<I>(*topics_)...};
  }

  std::array<TopicSpec, kCount> specs_;
  TopicTable table_;
  std::unique_ptr<Storage> topics_;  // on the heap: the topics never move once readers hold them
  std::array<Topic*, kCount> by_id_;
};

}  // namespace labmm::core::runtime
