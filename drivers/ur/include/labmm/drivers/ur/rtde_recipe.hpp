#pragma once
// An RTDE recipe: the ordered list of fields of one SETUP_OUTPUTS or SETUP_INPUTS request, with
// the byte offset of each value in a data package. Fixed capacity, no allocation: the read path
// decodes a package by offset, straight from the receive buffer.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "labmm/drivers/ur/rtde_fields.hpp"

namespace labmm::drivers::ur {

class RtdeRecipe {
 public:
  static constexpr std::size_t kMaxFields = 128;
  // UR's documentation caps the list of names at 2048 bytes.
  static constexpr std::size_t kMaxNamesBytes = 2048;

  void clear();
  // Appends a known field; false if the name is unknown, the recipe is full or too long.
  bool add(std::string_view name);
  // Appends every name of a comma-separated list; false (and cleared) on the first failure.
  bool add_csv(std::string_view csv);

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const RtdeFieldRef& field(std::size_t i) const { return fields_[i]; }
  std::size_t offset(std::size_t i) const { return offsets_[i]; }
  std::size_t payload_bytes() const { return payload_bytes_; }
  std::string_view names_csv() const { return {names_.data(), names_len_}; }
  std::string_view name(std::size_t i) const;
  // Index of a field by name, if the recipe has it.
  std::optional<std::size_t> find(std::string_view name) const;

  std::uint8_t id = 0;  // assigned by the controller

 private:
  std::array<RtdeFieldRef, kMaxFields> fields_{};
  std::array<std::uint16_t, kMaxFields> offsets_{};
  std::array<std::uint16_t, kMaxFields> name_at_{};
  std::array<std::uint16_t, kMaxFields> name_len_{};
  std::array<char, kMaxNamesBytes> names_{};
  std::size_t names_len_ = 0;
  std::size_t count_ = 0;
  std::size_t payload_bytes_ = 0;
};

// Calls fn(name) for every entry of a comma-separated list (empty entries included).
template <typename Fn>
void for_each_csv(std::string_view csv, Fn&& fn) {
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = csv.find(',', start);
    fn(csv.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) {
      return;
    }
    start = comma + 1;
  }
}

}  // namespace labmm::drivers::ur
