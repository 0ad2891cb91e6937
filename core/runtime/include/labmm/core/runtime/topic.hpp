#pragma once
// Topic: what every Ring and Latest shares. A name, and the one writer (and, for rings, the one
// reader) that claimed it when the system was wired. A second claim is refused with an error that
// names the topic and both claimants, so "exactly one writer per topic" holds by construction.
//
// Claims are made during wiring, on one thread, before the executive starts; they are not
// thread-safe and are never made inside a cyclic task.
#include <cstdint>
#include <string>

#include "labmm/core/runtime/wiring_error.hpp"

namespace labmm::core::runtime {

class TopicLog;

class Topic {
 public:
  explicit Topic(const char* name) : name_(name) {}
  Topic(const Topic&) = delete;
  Topic& operator=(const Topic&) = delete;

  const char* name() const { return name_; }
  const char* writer() const { return writer_; }  // nullptr until claimed
  const char* reader() const { return reader_; }  // rings only; nullptr until claimed

  // Records `who` as the topic's only writer. Throws WiringError on a second writer.
  void claim_writer(const char* who) { claim(writer_, who, "writer"); }
  // Records `who` as the only reader (single-consumer topics: Ring). Throws on a second reader.
  void claim_reader(const char* who) { claim(reader_, who, "reader"); }

  // The run-hash log this topic's publications are folded into (TopicLog::attach sets it at
  // wiring); nullptr: not logged, and publishing costs one branch.
  TopicLog* log() const { return log_; }
  std::uint16_t log_id() const { return log_id_; }
  void set_log(TopicLog* log, std::uint16_t id) {
    log_ = log;
    log_id_ = id;
  }

 protected:
  ~Topic() = default;

 private:
  void claim(const char*& slot, const char* who, const char* role) {
    if (slot != nullptr) {
      throw WiringError(std::string("topic '") + name_ + "' already has " + role + " '" + slot +
                        "'; '" + who + "' cannot also be its " + role);
    }
    slot = who;
  }

  const char* name_;
  const char* writer_ = nullptr;
  const char* reader_ = nullptr;

 protected:
  TopicLog* log_ = nullptr;
  std::uint16_t log_id_ = 0;
};

}  // namespace labmm::core::runtime
