#pragma once
// A texture laid out for FastPlaneRenderer's bilinear sampler, with pre-shrunk levels: one 64-bit
// word per texel holding B, G and R in 16-bit fields (bits 0, 16, 32), so a bilinear blend of the
// three channels is four scalar multiplies of whole words (a field never carries into the next:
// 255 × 256 < 2¹⁶), and one replicated column and row past the edges, so the sampler's right and
// lower neighbours need no clamp. Level k + 1 is level k's 2×2 box average (a mip chain): a large
// image seen small is sampled from the level whose texels are about a pixel apart, which is both
// the area-weighted picture a camera pixel records (bilinear on the full texture skips texels
// and aliases) and a small enough image to stay in the cache. Built once per texture (the cell's
// textures never change) and cached by the renderer. Internal to drivers/sim/world.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace labmm::drivers::sim::world {

struct PackedTexture {
  struct Level {
    std::vector<std::uint64_t> texels;
    std::vector<std::uint32_t> bgrx;  // the same texels as B, G, R, 0 bytes (for vector gathers)
    int stride = 0;                   // texels per row (cols + 1)
    int cols = 0;
    int rows = 0;
  };
  cv::Mat source;  // keeps the source's buffer alive, so its address identifies it
  std::vector<Level> levels;

  explicit PackedTexture(const cv::Mat& t) : source(t) {
    Level base = make(t.cols, t.rows);
    const int ch = t.channels();
    for (int y = 0; y < base.rows; ++y) {
      const unsigned char* src = t.ptr<unsigned char>(y);
      std::uint64_t* dst = row(base, y);
      for (int x = 0; x < base.cols; ++x) {
        const unsigned char* p = src + static_cast<std::ptrdiff_t>(x) * ch;
        const std::uint64_t b = p[0];
        const std::uint64_t g = ch == 3 ? p[1] : p[0];
        const std::uint64_t r = ch == 3 ? p[2] : p[0];
        dst[x] = b | (g << 16U) | (r << 32U);
      }
    }
    pad(base);
    levels.push_back(std::move(base));
    // Down to ~8 texels: below that a plane is a few pixels and the level does not matter.
    while (levels.back().cols >= 16 && levels.back().rows >= 16) {
      const Level& f = levels.back();
      Level c = make(f.cols / 2, f.rows / 2);
      constexpr std::uint64_t kTwo = 0x0000'0002'0002'0002ULL;
      constexpr std::uint64_t kMask = 0x0000'00FF'00FF'00FFULL;
      for (int y = 0; y < c.rows; ++y) {
        const std::uint64_t* a = row(f, 2 * y);
        const std::uint64_t* b = row(f, 2 * y + 1);
        std::uint64_t* dst = row(c, y);
        for (int x = 0; x < c.cols; ++x) {
          // Four fields of ≤ 255 sum to ≤ 1020: no carry between fields; rounded half up.
          dst[x] = ((a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1] + kTwo) >> 2U) & kMask;
        }
      }
      pad(c);
      levels.push_back(std::move(c));
    }
  }

  bool is(const cv::Mat& t) const {
    return t.data == source.data && t.cols == source.cols && t.rows == source.rows &&
           t.step == source.step && t.type() == source.type();
  }

 private:
  static Level make(int cols, int rows) {
    Level l;
    l.cols = cols;
    l.rows = rows;
    l.stride = cols + 1;
    l.texels.resize(static_cast<std::size_t>(l.stride) * static_cast<std::size_t>(rows + 1));
    return l;
  }
  static std::uint64_t* row(Level& l, int y) {
    return l.texels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(l.stride);
  }
  static const std::uint64_t* row(const Level& l, int y) {
    return l.texels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(l.stride);
  }
  // The replicated last column and row.
  static void pad(Level& l) {
    for (int y = 0; y < l.rows; ++y) {
      std::uint64_t* r = row(l, y);
      r[l.cols] = r[l.cols - 1];
    }
    std::copy(row(l, l.rows - 1), row(l, l.rows - 1) + l.stride, row(l, l.rows));
    l.bgrx.clear();
    l.bgrx.reserve(l.texels.size());
    for (const std::uint64_t t : l.texels) {
      l.bgrx.push_back(static_cast<std::uint32_t>((t & 0xFFU) | ((t >> 8U) & 0xFF00U) |
                                                  ((t >> 16U) & 0xFF0000U)));
    }
  }
};

}  // namespace labmm::drivers::sim::world
