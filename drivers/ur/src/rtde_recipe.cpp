#include "labmm/drivers/ur/rtde_recipe.hpp"

#include <algorithm>

namespace labmm::drivers::ur {

void RtdeRecipe::clear() {
  count_ = 0;
  payload_bytes_ = 0;
  names_len_ = 0;
  id = 0;
}

bool RtdeRecipe::add(std::string_view name) {
  const auto ref = rtde_find_field(name);
  const std::size_t extra = name.size() + (count_ > 0 ? 1 : 0);
  if (!ref || count_ == kMaxFields || names_len_ + extra > kMaxNamesBytes) {
    return false;
  }
  if (count_ > 0) {
    names_[names_len_++] = ',';
  }
  name_at_[count_] = static_cast<std::uint16_t>(names_len_);
  name_len_[count_] = static_cast<std::uint16_t>(name.size());
  std::copy(name.begin(), name.end(), names_.begin() + static_cast<std::ptrdiff_t>(names_len_));
  names_len_ += name.size();
  fields_[count_] = *ref;
  offsets_[count_] = static_cast<std::uint16_t>(payload_bytes_);
  payload_bytes_ += rtde_type_size(ref->type);
  ++count_;
  return true;
}

bool RtdeRecipe::add_csv(std::string_view csv) {
  bool ok = true;
  for_each_csv(csv, [&](std::string_view n) { ok = ok && add(n); });
  if (!ok) {
    clear();
  }
  return ok;
}

std::string_view RtdeRecipe::name(std::size_t i) const {
  return i < count_ ? std::string_view(names_.data() + name_at_[i], name_len_[i])
                    : std::string_view{};
}

std::optional<std::size_t> RtdeRecipe::find(std::string_view n) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (name(i) == n) {
      return i;
    }
  }
  return std::nullopt;
}

}  // namespace labmm::drivers::ur
