#pragma once
// Big-endian readers and writers over caller-owned buffers. Every UR interface is big-endian
// (IEEE-754 binary64 doubles). They never allocate and never throw: a reader past the end sets
// ok() false and returns zeros, a writer past the end sets ok() false and writes nothing, so
// parsers check ok() once at the end instead of after every field.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>

namespace labmm::drivers::ur {

class BeReader {
 public:
  explicit BeReader(std::span<const std::byte> data) : data_(data) {}
  bool ok() const { return ok_; }
  std::size_t remaining() const { return ok_ ? data_.size() - pos_ : 0; }
  std::size_t position() const { return pos_; }

  std::uint8_t u8() { return static_cast<std::uint8_t>(raw(1)); }
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(raw(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(raw(4)); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::uint64_t u64() { return raw(8); }
  double f64() { return std::bit_cast<double>(raw(8)); }
  bool skip(std::size_t n) {
    if (!need(n)) {
      return false;
    }
    pos_ += n;
    return true;
  }
  // The next n bytes as text (no copy); empty when short.
  std::string_view text(std::size_t n) {
    if (!need(n)) {
      return {};
    }
    std::string_view s(reinterpret_cast<const char*>(data_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::string_view rest() { return text(remaining()); }

 private:
  bool need(std::size_t n) {
    if (!ok_ || data_.size() - pos_ < n) {
      ok_ = false;
      return false;
    }
    return true;
  }
  std::uint64_t raw(std::size_t n) {
    if (!need(n)) {
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) {
      v = (v << 8) | static_cast<std::uint8_t>(data_[pos_ + i]);
    }
    pos_ += n;
    return v;
  }

  std::span<const std::byte> data_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

class BeWriter {
 public:
  explicit BeWriter(std::span<std::byte> out) : out_(out) {}
  bool ok() const { return ok_; }
  std::size_t size() const { return pos_; }
  std::span<const std::byte> written() const { return out_.first(pos_); }

  void u8(std::uint8_t v) { raw(v, 1); }
  void i8(std::int8_t v) { raw(static_cast<std::uint8_t>(v), 1); }
  void u16(std::uint16_t v) { raw(v, 2); }
  void u32(std::uint32_t v) { raw(v, 4); }
  void i32(std::int32_t v) { raw(static_cast<std::uint32_t>(v), 4); }
  void u64(std::uint64_t v) { raw(v, 8); }
  void f64(double v) { raw(std::bit_cast<std::uint64_t>(v), 8); }
  void text(std::string_view s) {
    if (!need(s.size())) {
      return;
    }
    std::memcpy(out_.data() + pos_, s.data(), s.size());
    pos_ += s.size();
  }
  // Overwrites a big-endian uint16/uint32 at an earlier position (frame sizes).
  void patch_u16(std::size_t at, std::uint16_t v) { patch(at, v, 2); }
  void patch_u32(std::size_t at, std::uint32_t v) { patch(at, v, 4); }

 private:
  bool need(std::size_t n) {
    if (!ok_ || out_.size() - pos_ < n) {
      ok_ = false;
      return false;
    }
    return true;
  }
  void raw(std::uint64_t v, std::size_t n) {
    if (!need(n)) {
      return;
    }
    patch(pos_, v, n);
    pos_ += n;
  }
  void patch(std::size_t at, std::uint64_t v, std::size_t n) {
    if (at + n > out_.size()) {
      ok_ = false;
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      out_[at + i] = static_cast<std::byte>((v >> (8 * (n - 1 - i))) & 0xFF);
    }
  }

  std::span<std::byte> out_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace labmm::drivers::ur
