#pragma once
// TopicTable: a validated topic table (topic_spec.hpp) against the task table it wires, and the
// record of which task took which side of which topic while the system was wired. Building one
// checks, and throws WiringError naming the topic otherwise:
//   - ids dense (0..n-1, in row order), names present and unique;
//   - exactly one writer: a task of the task table or kOutsideExecutive (the writer column
//     holds one; kNoWriter is refused);
//   - at least one reader, every reader a task of the table (or kOutsideReader), the writer
//     not among them;
//   - at most TopicLog::kMaxTopics topics in the run hash.
// While wiring, a task takes a topic only through claim_writer / claim_reader, which refuse any
// side the table does not list, so every task's inputs and outputs are in the table;
// check_complete() then refuses a table that lists a side nobody took (a stale row), and a
// topic whose writer claimed it under another task's name.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "labmm/core/runtime/task_table.hpp"
#include "labmm/core/runtime/topic.hpp"
#include "labmm/core/runtime/topic_spec.hpp"

namespace labmm::core::runtime {

class TopicTable {
 public:
  // Throws WiringError if the table breaks a rule above.
  TopicTable(std::span<const TopicSpec> topics, const TaskTable& tasks);

  std::size_t size() const { return specs_.size(); }
  const TopicSpec& spec(std::size_t id) const { return specs_[id]; }

  // Wiring: `task` (a task id, or kOutsideExecutive) takes the writer / a reader side of topic
  // `id`. Throws WiringError naming the topic and the task if the table does not list it so.
  void claim_writer(std::size_t id, std::uint16_t task);
  void claim_reader(std::size_t id, std::uint16_t task);

  // After wiring: every listed side was taken, and each topic's writer (Topic::writer(), the
  // name its LatestWriter gave) is the table's writer. `topics[id]` is topic id.
  void check_complete(std::span<Topic* const> topics) const;

  // The name of a writer or reader id ("outside" for kOutsideExecutive).
  std::string endpoint_name(std::uint16_t task) const;
  // One line per topic: name, writer -> readers, hashed (for docs and errors).
  std::string describe() const;

 private:
  [[noreturn]] void refuse(std::size_t id, const std::string& why) const;

  std::vector<TopicSpec> specs_;
  std::vector<std::string> task_names_;
  std::vector<bool> writer_claimed_;
  std::vector<std::uint32_t> readers_claimed_;
};

}  // namespace labmm::core::runtime
