#include "campaign/trial_set.hpp"

#include <cctype>
#include <charconv>

namespace labmm::firmware::campaign {

namespace {

bool parse_u64(const std::string& s, std::uint64_t& out) {
  if (s.empty() || !std::isdigit(static_cast<unsigned char>(s.front()))) return false;
  const auto* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

}  // namespace

std::string Shard::to_string() const {
  return std::to_string(index) + "/" + std::to_string(count);
}

std::optional<Shard> parse_shard(const std::string& text, std::string& error) {
  const auto slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parse_u64(text.substr(0, slash), s.index) ||
      !parse_u64(text.substr(slash + 1), s.count)) {
    error = "'" + text + "' is not I/N (two non-negative integers)";
    return std::nullopt;
  }
  if (s.count == 0 || s.index >= s.count) {
    error = "'" + text + "' needs 0 <= I < N (I counts from 0)";
    return std::nullopt;
  }
  return s;
}

std::vector<std::uint64_t> shard_trials(std::uint64_t trials, const Shard& shard) {
  std::vector<std::uint64_t> out;
  for (std::uint64_t i = shard.index; i < trials; i += shard.count) out.push_back(i);
  return out;
}

}  // namespace labmm::firmware::campaign
