#pragma once
// LatestWriter<T, H>: the one writer of a Latest topic. Constructing it claims the topic (a
// second writer throws WiringError, naming both), so the single-writer rule is checked when the
// system is wired. A task keeps one as a member named after the topic.
#include <cstdint>

#include "labmm/core/runtime/latest.hpp"
#include "labmm/core/runtime/tick.hpp"

namespace labmm::core::runtime {

template <typename T, std::size_t H = 4>
class LatestWriter {
 public:
  LatestWriter(Latest<T, H>& topic, const char* writer_name) : topic_(&topic) {
    topic.claim_writer(writer_name);
  }

  // From a cyclic task: visible to readers from this release's next boundary (LET).
  void publish(const Tick& tick, const T& value) noexcept {
    topic_->publish(value, tick.visible_frame());
  }
  // From outside the executive (a driver thread): visible at once.
  void publish_now(const T& value) noexcept { topic_->publish(value, 0); }

 private:
  Latest<T, H>* topic_;
};

}  // namespace labmm::core::runtime
