#include "labmm/core/runtime/topic_log.hpp"

namespace labmm::core::runtime {

void TopicLog::attach(Topic& topic) {
  if (topic.log() != nullptr) {
    throw WiringError(std::string("topic '") + topic.name() + "' is already attached to a log");
  }
  if (count_ == kMaxTopics) {
    throw WiringError(std::string("topic log is full (") + std::to_string(kMaxTopics) +
                      " topics); cannot attach '" + topic.name() + "'");
  }
  names_[count_] = topic.name();
  topic.set_log(this, static_cast<std::uint16_t>(count_));
  ++count_;
}

std::uint64_t TopicLog::hash() const noexcept {
  if (mode_ == TopicLogMode::kOrdered) return mix64(chain_ ^ messages_);
  std::uint64_t h = 0x243F6A8885A308D3ull;
  for (std::size_t i = 0; i < count_; ++i) h = mix64(h + lanes_[i].hash + lanes_[i].count);
  return h;
}

std::uint64_t TopicLog::messages() const noexcept {
  if (mode_ == TopicLogMode::kOrdered) return messages_;
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < count_; ++i) n += lanes_[i].count;
  return n;
}

std::string TopicLog::to_hex(std::uint64_t value) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i) {
    s[static_cast<std::size_t>(i)] = kDigits[value & 0xFU];
    value >>= 4;
  }
  return s;
}

std::string TopicLog::hex() const {
  return to_hex(hash());
}

}  // namespace labmm::core::runtime
