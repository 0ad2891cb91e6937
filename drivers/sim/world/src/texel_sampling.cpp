#include "texel_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include <immintrin.h>

namespace labmm::drivers::sim::world::raster {

namespace {

// The same blend, eight pixels at a time with AVX2 gathers of B, G, R, 0 texels (the scalar
// multiplies were the run's cost: six per pixel). The same integer operations per channel as
// blend_scalar, so both give the same bytes. Each step stores 28 bytes for 8 pixels' 24 (the last
// 4 are the next pixel's, rewritten after), so the run's last 2..9 pixels go through a buffer;
// the texel arrays hold 8 valid entries past n.
// x' = (a·(256 − w) + b·w + 128) >> 8 on 16-bit channels.
__attribute__((target("avx2"), always_inline)) inline __m256i lerp(__m256i a, __m256i b,
                                                                   __m256i w) {
  const __m256i full = _mm256_set1_epi16(256);
  const __m256i half = _mm256_set1_epi16(128);
  const __m256i s =
      _mm256_add_epi16(_mm256_mullo_epi16(a, _mm256_sub_epi16(full, w)), _mm256_mullo_epi16(b, w));
  return _mm256_srli_epi16(_mm256_add_epi16(s, half), 8);
}

// Four pixels' texel pairs (a texel and its right-hand neighbour, one 64-bit load each) from
// `base` at the texel offsets o[0..3], as [a0 a1 a2 a3 | b0 b1 b2 b3] (`split` reorders the
// loaded [a0 b0 a1 b1 | a2 b2 a3 b3]).
__attribute__((target("avx2"), always_inline)) inline __m256i pairs(const unsigned char* base,
                                                                    const std::int32_t* o,
                                                                    __m256i split) {
  auto at = [base](std::int32_t k) {
    return _mm_loadl_epi64(
        reinterpret_cast<const __m128i*>(base + 4 * static_cast<std::ptrdiff_t>(k)));
  };
  const __m128i p01 = _mm_unpacklo_epi64(at(o[0]), at(o[1]));
  const __m128i p23 = _mm_unpacklo_epi64(at(o[2]), at(o[3]));
  return _mm256_permutevar8x32_epi32(_mm256_setr_m128i(p01, p23), split);
}

// Eight pixels of the blend: their 24 bytes (and 4 more, the next pixel's) at o.
__attribute__((target("avx2"), always_inline)) inline void blend8(
    const unsigned char* tex8, std::ptrdiff_t below_bytes, const std::int32_t* texel,
    const std::int32_t* fx, const std::int32_t* fy, unsigned char* o) {
  const __m256i zero = _mm256_setzero_si256();
  // B G R x of four pixels → B G R of four pixels in the lane's first 12 bytes.
  const __m256i pack3 = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0,
                                         1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  const __m256i split = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  const __m256i top_lo = pairs(tex8, texel, split);
  const __m256i top_hi = pairs(tex8, texel + 4, split);
  const __m256i bot_lo = pairs(tex8 + below_bytes, texel, split);
  const __m256i bot_hi = pairs(tex8 + below_bytes, texel + 4, split);
  const __m256i a = _mm256_permute2x128_si256(top_lo, top_hi, 0x20);
  const __m256i b = _mm256_permute2x128_si256(top_lo, top_hi, 0x31);
  const __m256i c = _mm256_permute2x128_si256(bot_lo, bot_hi, 0x20);
  const __m256i d = _mm256_permute2x128_si256(bot_lo, bot_hi, 0x31);
  // Each pixel's weight in its four 16-bit channels: (w | w << 16) per pixel, then pixel
  // pairs as unpack{lo,hi}_epi8 order them (pixels 0, 1 | 2, 3 per 128-bit lane).
  const __m256i wx32 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(fx));
  const __m256i wy32 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(fy));
  const __m256i wx2 = _mm256_or_si256(wx32, _mm256_slli_epi32(wx32, 16));
  const __m256i wy2 = _mm256_or_si256(wy32, _mm256_slli_epi32(wy32, 16));
  const __m256i wxl = _mm256_unpacklo_epi32(wx2, wx2);
  const __m256i wxh = _mm256_unpackhi_epi32(wx2, wx2);
  const __m256i wyl = _mm256_unpacklo_epi32(wy2, wy2);
  const __m256i wyh = _mm256_unpackhi_epi32(wy2, wy2);
  const __m256i top_l = lerp(_mm256_unpacklo_epi8(a, zero), _mm256_unpacklo_epi8(b, zero), wxl);
  const __m256i top_h = lerp(_mm256_unpackhi_epi8(a, zero), _mm256_unpackhi_epi8(b, zero), wxh);
  const __m256i bot_l = lerp(_mm256_unpacklo_epi8(c, zero), _mm256_unpacklo_epi8(d, zero), wxl);
  const __m256i bot_h = lerp(_mm256_unpackhi_epi8(c, zero), _mm256_unpackhi_epi8(d, zero), wxh);
  const __m256i px = _mm256_packus_epi16(lerp(top_l, bot_l, wyl), lerp(top_h, bot_h, wyh));
  const __m256i bgr = _mm256_shuffle_epi8(px, pack3);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(o), _mm256_castsi256_si128(bgr));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 12), _mm256_extracti128_si256(bgr, 1));
}

}  // namespace

// Bilinear blend of pixels [i0, n) of a run, the three 16-bit fields of a texel at once:
// horizontally, rounded to 8 bits, then vertically (within 1 DN of one rounding at the end;
// 8-bit weights, as RgbdRenderer's float blend to ½ DN).
void blend_scalar(const PackedTexture::Level& t, const std::int32_t* texel, const std::int32_t* fx,
                  const std::int32_t* fy, int i0, int n, unsigned char* out) {
  constexpr std::uint64_t kHalf = 0x0000'0080'0080'0080ULL;
  constexpr std::uint64_t kMask = 0x0000'00FF'00FF'00FFULL;
  // From the B G R 0 bytes (the vector path's copy: one texture in the cache, not two).
  const std::uint32_t* tex = t.bgrx.data();
  const auto below = static_cast<std::size_t>(t.stride);
  auto fields = [](std::uint32_t x) {
    return (x & 0xFFULL) | ((x & 0xFF00ULL) << 8U) | ((x & 0xFF0000ULL) << 16U);
  };
  for (int i = i0; i < n; ++i) {
    const std::uint32_t* p = tex + texel[i];
    const auto wx = static_cast<std::uint64_t>(fx[i]);
    const auto wy = static_cast<std::uint64_t>(fy[i]);
    const std::uint64_t top =
        (((fields(p[0]) * (256U - wx) + fields(p[1]) * wx) + kHalf) >> 8U) & kMask;
    const std::uint64_t bottom =
        (((fields(p[below]) * (256U - wx) + fields(p[below + 1]) * wx) + kHalf) >> 8U) & kMask;
    const std::uint64_t c = (((top * (256U - wy) + bottom * wy) + kHalf) >> 8U) & kMask;
    unsigned char* o = out + 3 * static_cast<std::ptrdiff_t>(i);
    o[0] = static_cast<unsigned char>(c);
    o[1] = static_cast<unsigned char>(c >> 16U);
    o[2] = static_cast<unsigned char>(c >> 32U);
  }
}

// Zen 4's vpgatherdd is slow (one element per cycle or worse); each pixel's two horizontal
// neighbours are adjacent, so one 64-bit load fetches both, and two loads per pixel (upper and
// lower texel rows) replace four gathered elements.
__attribute__((target("avx2"))) void blend_avx2(const PackedTexture::Level& t,
                                                const std::int32_t* texel, const std::int32_t* fx,
                                                const std::int32_t* fy, int n, unsigned char* out) {
  const auto* tex8 = reinterpret_cast<const unsigned char*>(t.bgrx.data());
  const std::ptrdiff_t below_bytes = static_cast<std::ptrdiff_t>(t.stride) * 4;
  int i = 0;
  for (; i + 10 <= n; i += 8) {
    blend8(tex8, below_bytes, texel + i, fx + i, fy + i, out + 3 * static_cast<std::ptrdiff_t>(i));
  }
  // The last 2..9 pixels through a small buffer (the texel arrays are padded past n).
  for (; i < n; i += 8) {
    alignas(32) unsigned char last[32];
    blend8(tex8, below_bytes, texel + i, fx + i, fy + i, last);
    std::memcpy(out + 3 * static_cast<std::ptrdiff_t>(i), last,
                3 * static_cast<std::size_t>(std::min(8, n - i)));
  }
}

// Texels per pixel at image point (u, v) of a plane (image → texture map m): the longer of the
// texture steps for one pixel along u and along v; infinite where the plane is behind the camera.
double texels_per_pixel(const cv::Matx33d& m, double sg, double u, double v) {
  const double x = m(0, 0) * u + m(0, 1) * v + m(0, 2);
  const double y = m(1, 0) * u + m(1, 1) * v + m(1, 2);
  const double w = m(2, 0) * u + m(2, 1) * v + m(2, 2);
  if (!(w * sg > 1e-300)) {
    return std::numeric_limits<double>::infinity();
  }
  const double tx = x / w;
  const double ty = y / w;
  const double xu = (m(0, 0) - tx * m(2, 0)) / w;
  const double yu = (m(1, 0) - ty * m(2, 0)) / w;
  const double xv = (m(0, 1) - tx * m(2, 1)) / w;
  const double yv = (m(1, 1) - ty * m(2, 1)) / w;
  return std::sqrt(std::max(xu * xu + yu * yu, xv * xv + yv * yv));
}

// A run's texture coordinates: texel (x, y) = (X(i), Y(i)) / W(i), the homography's rows affine
// in i (from the run's first pixel), as 8-bit fixed point (round(256·x)), clamped to the texture
// (RgbdRenderer's clamp), split into the top-left texel's offset and the two 8-bit weights. The
// division and the conversions vectorise; the fetches do not (PackedTexture's blend is scalar).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void texel_row(
    std::int32_t* __restrict texel, std::int32_t* __restrict fx, std::int32_t* __restrict fy, int n,
    double x0, double dx, double y0, double dy, double w0, double dw, int xmax_fx, int ymax_fx,
    int stride) {
  for (int i = 0; i < n; ++i) {
    const auto di = static_cast<double>(i);
    const double scale = 256.0 / (w0 + dw * di);
    const int x = std::clamp(static_cast<int>((x0 + dx * di) * scale + 0.5), 0, xmax_fx);
    const int y = std::clamp(static_cast<int>((y0 + dy * di) * scale + 0.5), 0, ymax_fx);
    texel[i] = (y >> 8) * stride + (x >> 8);
    fx[i] = x & 255;
    fy[i] = y & 255;
  }
}

}  // namespace labmm::drivers::sim::world::raster
