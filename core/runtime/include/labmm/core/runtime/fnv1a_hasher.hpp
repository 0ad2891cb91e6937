#pragma once
// FNV-1a over the bit patterns of doubles and integers (byte by byte, least significant first:
// the bytes in memory on x86-64). Bit patterns, not rounded values, so any difference between two
// runs shows. The simulated world's state hash, the template-feature cache's content key and the
// determinism tests' digests are all this one hasher.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace labmm::core::runtime {

class Fnv1aHasher {
 public:
  void add(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h_ ^= (v >> (8 * i)) & 0xFFU;
      h_ *= 0x100000001B3ULL;
    }
  }
  void add(double v) { add(std::bit_cast<std::uint64_t>(v)); }
  void add(bool v) { add(static_cast<std::uint64_t>(v ? 1 : 0)); }
  // Bulk data (images): 8 bytes per multiply, then the tail byte by byte.
  void add_bytes(const std::uint8_t* p, std::size_t n) {
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w = 0;
      std::memcpy(&w, p + i, 8);
      h_ = (h_ ^ w) * 0x100000001B3ULL;
      h_ ^= h_ >> 29U;
    }
    for (; i < n; ++i) {
      h_ = (h_ ^ p[i]) * 0x100000001B3ULL;
    }
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xCBF29CE484222325ULL;
};

}  // namespace labmm::core::runtime
