#include "labmm/drivers/sim/world/fast_plane_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

// GCC 12 warns that the AVX-512 intrinsics' own undefined pass-through values may be used
// uninitialised (they are masked off).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#include <opencv2/imgproc.hpp>

#include "packed_texture.hpp"
#include "plane_raster.hpp"
#include "row_blur.hpp"

namespace labmm::drivers::sim::world {

namespace {

constexpr double kFarM = 20.0;  // RgbdRenderer's: no surface → 20 m
constexpr std::size_t kMaxCachedTextures = 64;
// Texels per pixel beyond which a plane is sampled from a pre-shrunk level (see slot_for).
constexpr double kShrinkAbove = 4.0;

// The row kernels below are built for AVX2 and for plain x86-64 (picked at load time); with no
// FMA contraction and the same operations lane by lane both give the same bytes. Each value is
// computed from its column directly (c + a·u, not a running sum), so the loops have no serial
// dependency and vectorise; VisibilityTruth evaluates the same expression.

// The background's 1/Z along a row, 20 m where it is farther or behind the camera.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void background_row(
    float* __restrict row, int w, double c, double a0, double far) {
  for (int u = 0; u < w; ++u) {
    const double iz = c + a0 * u;
    row[u] = static_cast<float>(iz > far ? iz : far);
  }
}

// The z-test of one plane over [us, ue] of a row: where its 1/Z is larger (nearer) than the
// buffer's, it takes the pixel (1/Z and the owner's slot). Texture and id come later, once per
// pixel, from the owner.
void ztest_scalar(float* drow, std::uint16_t* orow, int us, int ue, double c, double a0,
                  std::uint16_t slot) {
  for (int u = us; u <= ue; ++u) {
    const double iz = c + a0 * u;
    if (iz > static_cast<double>(drow[u])) {
      drow[u] = static_cast<float>(iz);
      orow[u] = slot;
    }
  }
}

// The same test eight pixels at a time (GCC left the conditional stores scalar): the same
// double products, sums and compare, so the same pixels are won; returns the first pixel it left
// to ztest_scalar.
__attribute__((target("avx2"))) int ztest_avx2(float* drow, std::uint16_t* orow, int us, int ue,
                                               double c, double a0, std::uint16_t slot) {
  const __m256d cv = _mm256_set1_pd(c);
  const __m256d av = _mm256_set1_pd(a0);
  const __m128i sv = _mm_set1_epi16(static_cast<short>(slot));
  const __m128i step = _mm_setr_epi32(0, 1, 2, 3);
  const __m256i even = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  int u = us;
  for (; u + 7 <= ue; u += 8) {
    const __m256d u0 = _mm256_cvtepi32_pd(_mm_add_epi32(_mm_set1_epi32(u), step));
    const __m256d u1 = _mm256_cvtepi32_pd(_mm_add_epi32(_mm_set1_epi32(u + 4), step));
    const __m256d iz0 = _mm256_add_pd(cv, _mm256_mul_pd(av, u0));
    const __m256d iz1 = _mm256_add_pd(cv, _mm256_mul_pd(av, u1));
    const __m256 old = _mm256_loadu_ps(drow + u);
    const __m256d old0 = _mm256_cvtps_pd(_mm256_castps256_ps128(old));
    const __m256d old1 = _mm256_cvtps_pd(_mm256_extractf128_ps(old, 1));
    // 64-bit lane masks → 32-bit (the even halves) → 16-bit.
    const __m256i m0 = _mm256_permutevar8x32_epi32(
        _mm256_castpd_si256(_mm256_cmp_pd(iz0, old0, _CMP_GT_OQ)), even);
    const __m256i m1 = _mm256_permutevar8x32_epi32(
        _mm256_castpd_si256(_mm256_cmp_pd(iz1, old1, _CMP_GT_OQ)), even);
    const __m256i m32 = _mm256_setr_m128i(_mm256_castsi256_si128(m0), _mm256_castsi256_si128(m1));
    const __m256 nearer = _mm256_setr_m128(_mm256_cvtpd_ps(iz0), _mm256_cvtpd_ps(iz1));
    _mm256_storeu_ps(drow + u, _mm256_blendv_ps(old, nearer, _mm256_castsi256_ps(m32)));
    const __m128i m16 =
        _mm_packs_epi32(_mm256_castsi256_si128(m32), _mm256_extracti128_si256(m32, 1));
    auto* o = reinterpret_cast<__m128i*>(orow + u);
    _mm_storeu_si128(o, _mm_blendv_epi8(_mm_loadu_si128(o), sv, m16));
  }
  return u;
}

// With AVX-512 the compare's mask drives masked stores of the floats and the owners, and masks
// cover the row's last pixels too (no scalar tail).
__attribute__((target("avx512f,avx512vl,avx512bw"))) void ztest_avx512(float* drow,
                                                                       std::uint16_t* orow, int us,
                                                                       int ue, double c, double a0,
                                                                       std::uint16_t slot) {
  const __m512d cv = _mm512_set1_pd(c);
  const __m512d av = _mm512_set1_pd(a0);
  const __m128i sv = _mm_set1_epi16(static_cast<short>(slot));
  const __m256i step = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  for (int u = us; u <= ue; u += 8) {
    const int left = ue + 1 - u;
    const auto live = static_cast<__mmask8>(left >= 8 ? 0xFF : (1U << left) - 1U);
    const __m512d uv = _mm512_cvtepi32_pd(_mm256_add_epi32(_mm256_set1_epi32(u), step));
    const __m512d iz = _mm512_add_pd(cv, _mm512_mul_pd(av, uv));
    const __m256 old = _mm256_maskz_loadu_ps(live, drow + u);
    const __mmask8 won = _mm512_mask_cmp_pd_mask(live, iz, _mm512_cvtps_pd(old), _CMP_GT_OQ);
    _mm256_mask_storeu_ps(drow + u, won, _mm512_cvtpd_ps(iz));
    _mm_mask_storeu_epi16(orow + u, won, sv);
  }
}

// `vector` off: the plain code (for the test that all paths win the same pixels).
void ztest_row(float* drow, std::uint16_t* orow, int us, int ue, double c, double a0,
               std::uint16_t slot, bool vector) {
  static const bool kAvx512 = __builtin_cpu_supports("avx512f") != 0 &&
                              __builtin_cpu_supports("avx512vl") != 0 &&
                              __builtin_cpu_supports("avx512bw") != 0;
  static const bool kAvx2 = __builtin_cpu_supports("avx2") != 0;
  if (kAvx512 && vector) {
    ztest_avx512(drow, orow, us, ue, c, a0, slot);
    return;
  }
  const int u = kAvx2 && vector ? ztest_avx2(drow, orow, us, ue, c, a0, slot) : us;
  ztest_scalar(drow, orow, u, ue, c, a0, slot);
}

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

// 1/Z → Z, and the jumps between neighbours of a row: jump[x] = |Z(x) − Z(x+1)| over the
// threshold, near[x] = that the right-hand one is the nearer.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void depth_row(
    const float* __restrict iz, float* __restrict z, unsigned char* __restrict jump,
    unsigned char* __restrict right_nearer, int w) {
  for (int x = 0; x < w; ++x) {
    z[x] = 1.0F / iz[x];
  }
  for (int x = 0; x + 1 < w; ++x) {
    const float z0 = z[x];
    const float z1 = z[x + 1];
    const float lo = z0 < z1 ? z0 : z1;
    const float t = 0.03F * lo;
    const float threshold = t > 0.01F ? t : 0.01F;
    const float diff = std::fabs(z0 - z1);
    jump[x] = static_cast<unsigned char>(diff > threshold);
    right_nearer[x] = static_cast<unsigned char>(z1 < z0);
  }
}

// RgbdRenderer's deterministic depth model (apply_depth_model without noise or dropout): no
// measurement beside a depth edge (the shadow band left of a nearer surface) or outside
// 0.1..10 m; otherwise the true depth rounded to the millimetre.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void depth_mm_row(
    const float* __restrict z, const unsigned char* __restrict invalid,
    std::uint16_t* __restrict out, int w) {
  for (int x = 0; x < w; ++x) {
    // Z ≤ 20 m (the background's far plane): the conversion cannot overflow. The range test on
    // the integer millimetres (100..10000), not on float Z: GCC does not vectorise a loop whose
    // float compares may trap (-ftrapping-math).
    const auto mm = static_cast<int>(z[x] * 1000.0F + 0.5F);
    const bool ok = (invalid[x] == 0) & (mm >= 100) & (mm <= 10000);
    out[x] = static_cast<std::uint16_t>(ok ? mm : 0);
  }
}

// The end of the run of orow[u]'s owner from u (the first pixel with another owner, or w):
// sixteen owners per compare.
__attribute__((target("avx2"))) int run_end_avx2(const std::uint16_t* orow, int u, int w) {
  const std::uint16_t s = orow[u];
  const __m256i key = _mm256_set1_epi16(static_cast<short>(s));
  int e = u + 1;
  for (; e + 16 <= w; e += 16) {
    const __m256i o = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(orow + e));
    const auto same = static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi16(o, key)));
    if (same != 0xFFFFFFFFU) {
      return e + __builtin_ctz(~same) / 2;
    }
  }
  while (e < w && orow[e] == s) {
    ++e;
  }
  return e;
}

int run_end(const std::uint16_t* orow, int u, int w) {
  static const bool kAvx2 = __builtin_cpu_supports("avx2") != 0;
  if (kAvx2) {
    return run_end_avx2(orow, u, w);
  }
  const std::uint16_t s = orow[u];
  int e = u + 1;
  while (e < w && orow[e] == s) {
    ++e;
  }
  return e;
}

__attribute__((target_clones("avx2", "default"))) void fill_ids(std::uint16_t* __restrict ids,
                                                                int n, std::uint16_t id) {
  for (int i = 0; i < n; ++i) {
    ids[i] = id;
  }
}

// A row's edge band from its jumps (RgbdRenderer's rule): both pixels of a jump, and left of a
// nearer right-hand surface the band's further pixels. As flags combined over whole rows (they
// vectorise; the jumps are rare, and a scan for them was branchy): invalid[x] = jump[x] |
// jump[x − 1] | (jump & nearer)[x + k] for k = 1 … band − 1. jump[w − 1] must be 0.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void edge_band_row(
    const unsigned char* __restrict jump, const unsigned char* __restrict nearer,
    unsigned char* __restrict invalid, int w, int band) {
  invalid[0] = jump[0];
  for (int x = 1; x < w; ++x) {
    invalid[x] = static_cast<unsigned char>(jump[x] | jump[x - 1]);
  }
  for (int k = 1; k < band; ++k) {
    for (int x = 0; x + k < w; ++x) {
      invalid[x] = static_cast<unsigned char>(invalid[x] | (jump[x + k] & nearer[x + k]));
    }
  }
}

// A row's gain × (1 − v·r²) per value (B, G, R alike), r² = ((x − cx)² + dy²) / r²max.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void vignette_row(
    float* __restrict f3, int w, double cx, double dy2, double r2max, double v, double gain) {
  for (int x = 0; x < w; ++x) {
    const double r2 = ((x - cx) * (x - cx) + dy2) / r2max;
    const auto f = static_cast<float>((1.0 - v * r2) * gain);
    f3[3 * x] = f;
    f3[3 * x + 1] = f;
    f3[3 * x + 2] = f;
  }
}

// In place: saturate(round_half_even(float(value) · f + bias)) (convertTo's cvRound and
// saturation).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void gain_row(
    unsigned char* __restrict row, const float* __restrict f, float bias, int n) {
  for (int i = 0; i < n; ++i) {
    const float q = static_cast<float>(row[i]) * f[i] + bias;
    const auto r = static_cast<int>(std::nearbyint(q));
    row[i] = static_cast<unsigned char>(r < 0 ? 0 : (r > 255 ? 255 : r));
  }
}

// One row of the depth model from the row's 1/Z: the true depth, the edge band, the millimetres.
void depth_to_mm_row(int edge_band_px, const float* iz, float* z, std::uint16_t* mm,
                     unsigned char* scratch, int w) {
  unsigned char* jump = scratch;
  unsigned char* nearer = jump + w;
  unsigned char* invalid = nearer + w;
  depth_row(iz, z, jump, nearer, w);
  jump[w - 1] = 0;  // no right-hand neighbour
  if (edge_band_px > 0) {
    edge_band_row(jump, nearer, invalid, w, edge_band_px);
  } else {
    std::memset(invalid, 0, static_cast<std::size_t>(w));
  }
  depth_mm_row(z, invalid, mm, w);
}

}  // namespace

const PackedTexture* FastPlaneRenderer::packed(const cv::Mat& texture) {
  for (const auto& t : textures_) {
    if (t->is(texture)) {
      return t.get();
    }
  }
  if (textures_.size() >= kMaxCachedTextures) {
    textures_.clear();  // a caller that keeps swapping textures: start again (never the cell)
  }
  textures_.push_back(std::make_shared<const PackedTexture>(texture));
  return textures_.back().get();
}

FastPlaneRenderer::Slot FastPlaneRenderer::slot_for(const PlaneRaster& r, const PackedTexture* t,
                                                    std::uint16_t id) {
  // The plane's smallest texel-to-pixel ratio over its box (the corners and the centre in front
  // of the camera) picks one level for the whole plane (no seams): the full texture up to
  // kShrinkAbove texels per pixel, then the level that keeps ≥ kShrinkAbove / 2 everywhere.
  // Why not shrink from 2: RgbdRenderer point-samples the full texture, and so did the camera
  // the perception figures were measured on; with the cover (~2.4 texels per pixel from the
  // start pose) area-averaged at level 1, the campaign's pose error rose (12 trials, seed 3:
  // mean 0.224 → 0.242 mm, p95 0.32 → 0.38 mm), at a CPU saving within the run-to-run noise.
  double rho = std::numeric_limits<double>::infinity();
  const double um = 0.5 * (r.ua + r.ub);
  const double vm = 0.5 * (r.va + r.vb);
  for (const auto& [u, v] : {std::pair{double(r.ua), double(r.va)},
                             {double(r.ub), double(r.va)},
                             {double(r.ua), double(r.vb)},
                             {double(r.ub), double(r.vb)},
                             {um, vm}}) {
    rho = std::min(rho, texels_per_pixel(r.hinv, r.sg, u, v));
  }
  int level = 0;
  while (level + 1 < static_cast<int>(t->levels.size()) && rho >= kShrinkAbove) {
    rho *= 0.5;
    ++level;
  }
  const PackedTexture::Level& base = t->levels.front();
  const PackedTexture::Level& l = t->levels[static_cast<std::size_t>(level)];
  // Texel centres at integers on every level: x_l = (x₀ + ½)·s − ½, s = cols_l / cols₀.
  const double sx = static_cast<double>(l.cols) / base.cols;
  const double sy = static_cast<double>(l.rows) / base.rows;
  const cv::Matx33d shrink(sx, 0.0, 0.5 * sx - 0.5, 0.0, sy, 0.5 * sy - 0.5, 0.0, 0.0, 1.0);
  return {shrink * r.hinv, t, level, id};
}

void FastPlaneRenderer::sample_run(const Slot& s, int v, int u0, int n, unsigned char* out) {
  const PackedTexture::Level& t = s.texture->levels[static_cast<std::size_t>(s.level)];
  const cv::Matx33d& m = s.hinv;
  texel_row(texel_.data(), fx_.data(), fy_.data(), n, m(0, 0) * u0 + m(0, 1) * v + m(0, 2), m(0, 0),
            m(1, 0) * u0 + m(1, 1) * v + m(1, 2), m(1, 0), m(2, 0) * u0 + m(2, 1) * v + m(2, 2),
            m(2, 0), (t.cols - 1) * 256, (t.rows - 1) * 256, t.stride);
  static const bool kAvx2 = __builtin_cpu_supports("avx2") != 0;
  if (kAvx2 && vector_blend_) {
    // The vector blend's last step reads up to 8 entries past n: the run's last texel again.
    for (int i = n; i < n + 8; ++i) {
      texel_[static_cast<std::size_t>(i)] = texel_[static_cast<std::size_t>(n - 1)];
      fx_[static_cast<std::size_t>(i)] = fx_[static_cast<std::size_t>(n - 1)];
      fy_[static_cast<std::size_t>(i)] = fy_[static_cast<std::size_t>(n - 1)];
    }
    blend_avx2(t, texel_.data(), fx_.data(), fy_.data(), n, out);
  } else {
    blend_scalar(t, texel_.data(), fx_.data(), fy_.data(), 0, n, out);
  }
}

FastPlaneRenderer::FastPlaneRenderer() = default;
FastPlaneRenderer::~FastPlaneRenderer() = default;
FastPlaneRenderer::FastPlaneRenderer(FastPlaneRenderer&&) noexcept = default;
FastPlaneRenderer& FastPlaneRenderer::operator=(FastPlaneRenderer&&) noexcept = default;

void FastPlaneRenderer::render(const core::vision::RenderScene& scene,
                               core::vision::RenderedFrame& out) {
  const int w = scene.camera.width_px;
  const int h = scene.camera.height_px;
  const cv::Matx33d k(scene.camera.fx_px, 0.0, scene.camera.cx_px, 0.0, scene.camera.fy_px,
                      scene.camera.cy_px, 0.0, 0.0, 1.0);
  const cv::Matx33d kinv = k.inv();
  out.colour.create(h, w, CV_8UC3);
  out.id.create(h, w, CV_16UC1);
  out.depth_true_m.create(h, w, CV_32FC1);
  out.depth_mm.create(h, w, CV_16UC1);
  const auto wz = static_cast<std::size_t>(w);
  inv_depth_.resize(wz);
  owner_.resize(wz);
  texel_.resize(wz + 8);
  fx_.resize(wz + 8);
  fy_.resize(wz + 8);
  invalid_.resize(3 * wz);
  slots_.resize(scene.planes.size());
  if (scene.planes.size() >= 0xFFFFU) {
    throw std::invalid_argument("FastPlaneRenderer: more than 65534 planes");
  }

  // Each plane's raster set-up once; the planes that draw nothing are left out.
  rasters_.clear();
  drawn_.clear();
  for (std::size_t i = 0; i < scene.planes.size(); ++i) {
    const core::vision::TexturedPlane& p = scene.planes[i];
    PlaneRaster r;
    if (!r.setup(k, kinv, p, w, h)) {
      continue;
    }
    slots_[i] = slot_for(r, packed(p.texture), static_cast<std::uint16_t>(p.id));
    rasters_.push_back(r);
    drawn_.push_back(static_cast<std::uint16_t>(i + 1));
  }

  // Background n·X = d: 1/Z = (n·K⁻¹[u v 1]) / d, affine in (u, v); beyond 20 m (or behind)
  // it reads 20 m, as RgbdRenderer's.
  const cv::Vec3d bg = kinv.t() * scene.background_normal;
  const double bg_d = scene.background_d;
  const bool bg_seen = std::abs(bg_d) > 1e-12;
  const bool blur = scene.photometric.blur_sigma_px > 0.05;
  if (blur && !blur_) {
    blur_ = std::make_unique<RowBlur>();
  }
  const bool row_blur = blur && blur_->configure(scene.photometric.blur_sigma_px, w, h);

  // Row by row, every pass while the row is in the cache: the z-test of every plane (in the
  // scene's order: ties go to the earlier plane), then the owner runs (id, texels or the
  // background's grey), the blur's horizontal half (and the vertical half of the row its radius
  // above), the depth model.
  float* iz = inv_depth_.data();
  std::uint16_t* orow = owner_.data();
  for (int v = 0; v < h; ++v) {
    background_row(iz, w, bg_seen ? (bg[1] * v + bg[2]) / bg_d : 0.0, bg_seen ? bg[0] / bg_d : 0.0,
                   1.0 / kFarM);
    std::memset(orow, 0, wz * sizeof(std::uint16_t));
    for (std::size_t j = 0; j < rasters_.size(); ++j) {
      const PlaneRaster& r = rasters_[j];
      int us = 0;
      int ue = -1;
      if (v >= r.va && v <= r.vb && r.row(v, us, ue)) {
        ztest_row(iz, orow, us, ue, r.row_inv_depth(v), r.a[0], drawn_[j], vector_blend_);
      }
    }
    auto* irow = out.id.ptr<std::uint16_t>(v);
    unsigned char* crow = out.colour.ptr<unsigned char>(v);
    int u = 0;
    while (u < w) {
      const std::uint16_t s = orow[u];
      const int e = run_end(orow, u, w);
      if (s == 0) {
        fill_ids(irow + u, e - u, 0);
        std::memset(crow + 3 * static_cast<std::ptrdiff_t>(u), 128,
                    3 * static_cast<std::size_t>(e - u));
      } else {
        const Slot& slot = slots_[s - 1U];
        fill_ids(irow + u, e - u, slot.id);
        sample_run(slot, v, u, e - u, crow + 3 * static_cast<std::ptrdiff_t>(u));
      }
      u = e;
    }
    if (row_blur) {
      blur_->push(out.colour, v);
    }
    // The deterministic half of the depth model (its edge band, the range); the random half
    // runs in FastSensorNoise.
    depth_to_mm_row(scene.depth.edge_band_px, iz, out.depth_true_m.ptr<float>(v),
                    out.depth_mm.ptr<std::uint16_t>(v), invalid_.data(), w);
  }
  if (row_blur) {
    blur_->finish(out.colour);
  }
  photometric(scene.photometric, !row_blur && blur, out.colour);
}

void FastPlaneRenderer::photometric(const core::vision::PhotometricModel& m, bool blur,
                                    cv::Mat& colour) {
  if (blur) {
    cv::GaussianBlur(colour, blurred_, cv::Size(0, 0), m.blur_sigma_px);
    std::swap(blurred_, colour);
  }
  if (gain_in_post_) {
    return;
  }
  // colour × gain × (1 − v·r²) + bias, rounded to nearest (even) and saturated: the bytes of the
  // OpenCV chain this replaces (convertTo to float, multiply by a CV_32FC3 factor image,
  // convertTo with the bias), in one pass, the factor row computed on the fly (the same double
  // expression, then float) instead of streaming a 3.7 MB factor image.
  const int w = colour.cols;
  const int h = colour.rows;
  vignette_row_.resize(3 * static_cast<std::size_t>(w));
  const double cx = (w - 1) * 0.5;
  const double cy = (h - 1) * 0.5;
  const double r2max = cx * cx + cy * cy;
  const auto bias = static_cast<float>(m.bias);
  for (int y = 0; y < h; ++y) {
    vignette_row(vignette_row_.data(), w, cx, (y - cy) * (y - cy), r2max, m.vignetting, m.gain);
    unsigned char* row = colour.ptr<unsigned char>(y);
    gain_row(row, vignette_row_.data(), bias, 3 * w);
  }
}

}  // namespace labmm::drivers::sim::world
