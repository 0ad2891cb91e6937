#include "labmm/core/runtime/topic_table.hpp"

#include <cstring>
#include <set>
#include <string_view>

#include "labmm/core/runtime/topic_log.hpp"
#include "labmm/core/runtime/wiring_error.hpp"

namespace labmm::core::runtime {

TopicTable::TopicTable(std::span<const TopicSpec> topics, const TaskTable& tasks)
    : specs_(topics.begin(), topics.end()),
      writer_claimed_(topics.size(), false),
      readers_claimed_(topics.size(), 0) {
  for (std::size_t t = 0; t < tasks.size(); ++t) task_names_.emplace_back(tasks.spec(t).name);
  if (tasks.size() > static_cast<std::size_t>(kMaxTopicTableTasks)) {
    throw WiringError("topic table: more than " + std::to_string(kMaxTopicTableTasks) +
                      " tasks do not fit the readers column");
  }
  const std::uint32_t task_bits =
      tasks.size() == 0 ? 0u : static_cast<std::uint32_t>((1ull << tasks.size()) - 1);
  std::set<std::string_view> names;
  std::size_t hashed = 0;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const TopicSpec& s = specs_[i];
    if (s.name == nullptr || s.name[0] == '\0') {
      throw WiringError("topic table: row " + std::to_string(i) + " has no name");
    }
    if (s.id != i) refuse(i, "has id " + std::to_string(s.id) + " in row " + std::to_string(i));
    if (!names.insert(s.name).second) refuse(i, "is listed twice");
    if (s.writer == kNoWriter) refuse(i, "has no writer");
    if (s.writer != kOutsideExecutive && s.writer >= tasks.size()) {
      refuse(i, "names writer task id " + std::to_string(s.writer) + ", which is not in the table");
    }
    if (s.readers == 0) refuse(i, "has no reader");
    if ((s.readers & ~(task_bits | kOutsideReader)) != 0) {
      refuse(i, "names a reader that is not a task of the table");
    }
    if (s.writer != kOutsideExecutive && (s.readers & (1u << s.writer)) != 0) {
      refuse(i, "is read by its own writer '" + endpoint_name(s.writer) + "'");
    }
    if (s.hashed) ++hashed;
  }
  if (hashed > TopicLog::kMaxTopics) {
    throw WiringError("topic table: more than " + std::to_string(TopicLog::kMaxTopics) +
                      " topics in the run hash");
  }
}

void TopicTable::refuse(std::size_t id, const std::string& why) const {
  throw WiringError(std::string("topic '") + specs_[id].name + "' " + why);
}

std::string TopicTable::endpoint_name(std::uint16_t task) const {
  if (task == kOutsideExecutive) return "outside";
  if (task < task_names_.size()) return task_names_[task];
  return "task id " + std::to_string(task);
}

void TopicTable::claim_writer(std::size_t id, std::uint16_t task) {
  if (id >= specs_.size()) throw WiringError("topic id " + std::to_string(id) + " is not a topic");
  if (specs_[id].writer != task) {
    refuse(id, "is written by '" + endpoint_name(specs_[id].writer) + "' in the table; '" +
                   endpoint_name(task) + "' cannot write it");
  }
  if (writer_claimed_[id]) refuse(id, "already has its writer '" + endpoint_name(task) + "'");
  writer_claimed_[id] = true;
}

void TopicTable::claim_reader(std::size_t id, std::uint16_t task) {
  if (id >= specs_.size()) throw WiringError("topic id " + std::to_string(id) + " is not a topic");
  const std::uint32_t bit =
      task == kOutsideExecutive ? kOutsideReader : (task < kMaxTopicTableTasks ? 1u << task : 0u);
  if (bit == 0 || (specs_[id].readers & bit) == 0) {
    refuse(id, "does not list '" + endpoint_name(task) + "' among its readers");
  }
  readers_claimed_[id] |= bit;
}

void TopicTable::check_complete(std::span<Topic* const> topics) const {
  if (topics.size() != specs_.size()) {
    throw WiringError("topic table: " + std::to_string(specs_.size()) + " rows but " +
                      std::to_string(topics.size()) + " topics");
  }
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const TopicSpec& s = specs_[i];
    if (std::strcmp(topics[i]->name(), s.name) != 0) {
      refuse(i, std::string("is bound to topic '") + topics[i]->name() + "'");
    }
    if (!writer_claimed_[i])
      refuse(i, "lists writer '" + endpoint_name(s.writer) + "', which never takes it");
    const char* w = topics[i]->writer();
    if (s.writer != kOutsideExecutive && (w == nullptr || endpoint_name(s.writer) != w)) {
      refuse(i, "is written by '" + std::string(w == nullptr ? "nobody" : w) +
                    "' but the table names '" + endpoint_name(s.writer) + "'");
    }
    const std::uint32_t missing = s.readers & ~readers_claimed_[i];
    if (missing != 0) {
      std::uint16_t t = 0;
      while (t < kMaxTopicTableTasks && (missing & (1u << t)) == 0) ++t;
      refuse(i, "lists reader '" + endpoint_name(t < kMaxTopicTableTasks ? t : kOutsideExecutive) +
                    "', which never reads it");
    }
  }
}

std::string TopicTable::describe() const {
  std::string out;
  for (const TopicSpec& s : specs_) {
    out += s.name;
    out += ": " + endpoint_name(s.writer) + " ->";
    for (std::uint16_t t = 0; t < task_names_.size(); ++t) {
      if ((s.readers & (1u << t)) != 0) out += " " + task_names_[t];
    }
    if ((s.readers & kOutsideReader) != 0) out += " outside";
    out += s.hashed ? " (hashed)\n" : "\n";
  }
  return out;
}

}  // namespace labmm::core::runtime
