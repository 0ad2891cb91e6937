#include "labmm/drivers/sim/world/fast_sensor_noise.hpp"

// GCC 12's AVX-512 headers start some intrinsics from a self-initialised "undefined" vector,
// which -Wuninitialized reports where they inline (a known false positive of those headers).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>

namespace labmm::drivers::sim::world {

namespace {

// The 16-point distribution a nibble picks: ±{2, 5, 7, 15, 16, 22, 30, 50}. Chosen (a search
// over integers ≤ 63, so that two sums of two fit a signed byte) for the sum of four: mean 0,
// variance 2221.5, kurtosis 3 + (3.0044 − 3)/4 = 3.001, P(|z| > 2) 0.0454 and P(|z| > 3)
// 0.00272 (the normal's 0.0455, 0.0027), CDF within 0.0034 of Φ with continuity correction
// (the Irwin–Hall sum of eight nibbles used before: 0.0035 and kurtosis 2.85, from 32 bits).
constexpr std::array<std::int8_t, 16> kNormalTable = {-50, -30, -22, -16, -15, -7, -5, -2,
                                                      2,   5,   7,   15,  16,  22, 30, 50};

// SplitMix64's finaliser: derives the frame's two 32-bit keys from its 64-bit seed.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

// One round of a 32-bit integer hash (xorshift-multiply, "lowbias32"'s constants) over an index
// keyed multiplicatively (k0 odd): the inputs i·k0 + k1 are a different arithmetic progression
// for every frame, not a shifted copy of another frame's (with a single additive key, frame b
// would be frame a shifted by some index). 32-bit multiplies vectorise (vpmulld).
constexpr std::uint32_t kMix1 = 0x7FEB352DU;
constexpr std::uint32_t kMix2 = 0x846CA68BU;
inline std::uint32_t hash32_once(std::uint32_t i, std::uint32_t k0, std::uint32_t k1) {
  std::uint32_t x = i * k0 + k1;
  x ^= x >> 16U;
  x *= kMix1;
  x ^= x >> 15U;
  x *= kMix2;
  x ^= x >> 16U;
  return x;
}

// A byte's two nibbles' table values summed (the portable path's lookup: two per deviate, not
// four; the same integers as the vector paths' nibble sums).
constexpr std::array<std::int16_t, 256> kByteSums = [] {
  std::array<std::int16_t, 256> t{};
  for (std::size_t b = 0; b < t.size(); ++b) {
    t[b] = static_cast<std::int16_t>(kNormalTable[b & 0xFU] + kNormalTable[b >> 4U]);
  }
  return t;
}();

// The normal deviate of 16 random bits, in units of 1 / kNormalSumSd (|n| ≤ 200).
inline int normal16(std::uint32_t bits) {
  return kByteSums[bits & 0xFFU] + kByteSums[(bits >> 8U) & 0xFFU];
}

// vpmulhrsw of one lane: round(a·b / 2^15), halves up.
inline int mulhrs(int a, int b) {
  return (a * b + 0x4000) >> 15;
}

// Everything a colour row needs besides its pixels.
struct ColourRow {
  const std::int32_t* column_c;  // the factor's column part per value of the row, in 2^-ps
  std::int32_t a_row;            // the factor's row part, in 2^-ps
  std::int32_t bias_q;           // bias · 2^ps + the half for rounding
  int ps;                        // photometric shift
  const std::int16_t* sigma_q;   // σ(level) / kNormalSumSd · 2^(8 + g)
  int g;                         // noise shift
  std::uint32_t first;           // the row's first value's index in the image
  std::uint32_t k0;
  std::uint32_t k1;
};

// One colour value, as every lane of the vector paths computes it.
inline std::uint8_t colour_value(std::uint8_t in, int i, std::uint32_t pair_hash,
                                 const ColourRow& r) {
  // Photometric in 32-bit fixed point: level = round(in · factor + bias), half up (the shift's
  // choice keeps every term within int32: no wrap-around in any path).
  const std::int32_t t = (in * (r.a_row - r.column_c[i]) + r.bias_q) >> r.ps;
  const int level = std::clamp(t, 0, 255);
  // Noise: the value's half of its pair's hash (even index: low half).
  const std::uint32_t bits =
      (r.first + static_cast<std::uint32_t>(i)) & 1U ? pair_hash >> 16U : pair_hash & 0xFFFFU;
  const int noise = mulhrs(normal16(bits) * 128, r.sigma_q[level]);
  const int half = r.g > 0 ? 1 << (r.g - 1) : 0;
  return static_cast<std::uint8_t>(std::clamp(level + ((noise + half) >> r.g), 0, 255));
}

// Values [from, to) of a colour row, one at a time (any x86-64, and the vector path's edges).
void colour_span(std::uint8_t* row, int from, int to, const ColourRow& r) {
  std::uint32_t h = 0;
  for (int i = from; i < to; ++i) {
    const std::uint32_t index = r.first + static_cast<std::uint32_t>(i);
    if (i == from || (index & 1U) == 0) {  // one hash per pair
      h = hash32_once(index >> 1U, r.k0, r.k1);
    }
    row[i] = colour_value(row[i], i, h, r);
  }
}

// Everything a depth row needs besides its pixels.
struct DepthRow {
  float scale;               // 1 + scale bias
  float k_sd;                // σ_Z / Z² per unit of the table normal: k / kNormalSumSd
  std::uint32_t drop_below;  // dropout · 2^16
  std::uint32_t first;
  std::uint32_t k0;
  std::uint32_t k1;
};

// One depth pixel: the renderer's 0 (edge band, out of range) stays 0; elsewhere the true depth
// with its scale bias and σ_Z = k·Z², dropped when the hash's upper 16 bits fall below
// `drop_below`, kept within 100..10000 mm, rounded half up. The float operations in this order,
// with no contraction, in both paths.
inline std::uint16_t depth_value(std::uint16_t measured, float z_true, std::uint32_t h,
                                 const DepthRow& r) {
  const float kn = static_cast<float>(normal16(h & 0xFFFFU)) * r.k_sd;
  const float z = z_true * r.scale;
  const float zn = z + (z * z) * kn;
  const int mm = static_cast<int>(zn * 1000.0F + 0.5F);  // z < 20 m: no overflow
  const bool keep = (measured != 0) & ((h >> 16U) >= r.drop_below) & (mm >= 100) & (mm <= 10000);
  return static_cast<std::uint16_t>(keep ? mm : 0);
}

void depth_span(std::uint16_t* out, const float* z_true, int from, int to, const DepthRow& r) {
  for (int i = from; i < to; ++i) {
    const std::uint32_t h = hash32_once(r.first + static_cast<std::uint32_t>(i), r.k0, r.k1);
    out[i] = depth_value(out[i], z_true[i], h, r);
  }
}

// ---- AVX-512 (F + BW): the same operations, 32 colour values or 16 depth pixels per step ----

#define LABMM_AVX512 __attribute__((target("avx512f,avx512bw")))

LABMM_AVX512 inline __m512i hash_lanes(__m512i x) {
  x = _mm512_xor_si512(x, _mm512_srli_epi32(x, 16));
  x = _mm512_mullo_epi32(x, _mm512_set1_epi32(static_cast<int>(kMix1)));
  x = _mm512_xor_si512(x, _mm512_srli_epi32(x, 15));
  x = _mm512_mullo_epi32(x, _mm512_set1_epi32(static_cast<int>(kMix2)));
  return _mm512_xor_si512(x, _mm512_srli_epi32(x, 16));
}

// normal16 of both halves of each 32-bit lane, as 16-bit lanes (low half first): the nibbles
// pick table bytes with vpshufb, vpmaddubsw adds them in pairs of bytes.
LABMM_AVX512 inline __m512i normal_pairs(__m512i h, __m512i table) {
  const __m512i nibble = _mm512_set1_epi8(0x0F);
  const __m512i lo = _mm512_and_si512(h, nibble);
  const __m512i hi = _mm512_and_si512(_mm512_srli_epi32(h, 4), nibble);
  const __m512i sum =
      _mm512_add_epi8(_mm512_shuffle_epi8(table, lo), _mm512_shuffle_epi8(table, hi));
  return _mm512_maddubs_epi16(_mm512_set1_epi8(1), sum);
}

LABMM_AVX512 __m512i table_lanes() {
  return _mm512_broadcast_i32x4(
      _mm_loadu_si128(reinterpret_cast<const __m128i*>(kNormalTable.data())));
}

// The colour row from `from` (its value index even) in steps of 32; returns where it stopped.
LABMM_AVX512 int colour_avx512(std::uint8_t* row, int from, int n, const ColourRow& r) {
  const __m512i table = table_lanes();
  const __m512i a_row = _mm512_set1_epi32(r.a_row);
  const __m512i bias = _mm512_set1_epi32(r.bias_q);
  const __m128i ps = _mm_cvtsi32_si128(r.ps);
  // The low words of two vectors of 32-bit levels, in order (the levels fit 16 bits).
  static constexpr std::array<std::int16_t, 32> kEven = {0,  2,  4,  6,  8,  10, 12, 14, 16, 18, 20,
                                                         22, 24, 26, 28, 30, 32, 34, 36, 38, 40, 42,
                                                         44, 46, 48, 50, 52, 54, 56, 58, 60, 62};
  const __m512i even = _mm512_loadu_si512(kEven.data());
  const __m128i g = _mm_cvtsi32_si128(r.g);
  const __m512i half = _mm512_set1_epi16(static_cast<std::int16_t>(r.g > 0 ? 1 << (r.g - 1) : 0));
  const __m512i zero = _mm512_setzero_si512();
  const __m512i top = _mm512_set1_epi16(255);
  const __m512i bit6 = _mm512_set1_epi16(64);
  const __m512i bit7 = _mm512_set1_epi16(128);
  __m512i sigma[8];
  for (int k = 0; k < 8; ++k) {
    sigma[k] = _mm512_loadu_si512(r.sigma_q + 32 * k);
  }
  // The 16 pairs' hash inputs, (pair + j)·k0 + k1, advanced by 16·k0 per step.
  const std::uint32_t pair0 = (r.first + static_cast<std::uint32_t>(from)) >> 1U;
  __m512i key = _mm512_add_epi32(
      _mm512_mullo_epi32(
          _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(pair0)),
                           _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)),
          _mm512_set1_epi32(static_cast<int>(r.k0))),
      _mm512_set1_epi32(static_cast<int>(r.k1)));
  const __m512i step = _mm512_set1_epi32(static_cast<int>(16U * r.k0));
  int i = from;
  for (; i + 32 <= n; i += 32) {
    const __m512i in_lo =
        _mm512_cvtepu8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + i)));
    const __m512i in_hi =
        _mm512_cvtepu8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + i + 16)));
    const __m512i f_lo = _mm512_sub_epi32(a_row, _mm512_loadu_si512(r.column_c + i));
    const __m512i f_hi = _mm512_sub_epi32(a_row, _mm512_loadu_si512(r.column_c + i + 16));
    const __m512i t_lo =
        _mm512_sra_epi32(_mm512_add_epi32(_mm512_mullo_epi32(in_lo, f_lo), bias), ps);
    const __m512i t_hi =
        _mm512_sra_epi32(_mm512_add_epi32(_mm512_mullo_epi32(in_hi, f_hi), bias), ps);
    const __m512i t = _mm512_permutex2var_epi16(t_lo, even, t_hi);
    const __m512i level = _mm512_min_epi16(_mm512_max_epi16(t, zero), top);
    // σ by level: four 64-entry word tables, then the level's bits 6 and 7 pick one.
    const __m512i s0 = _mm512_permutex2var_epi16(sigma[0], level, sigma[1]);
    const __m512i s1 = _mm512_permutex2var_epi16(sigma[2], level, sigma[3]);
    const __m512i s2 = _mm512_permutex2var_epi16(sigma[4], level, sigma[5]);
    const __m512i s3 = _mm512_permutex2var_epi16(sigma[6], level, sigma[7]);
    const __mmask32 m6 = _mm512_test_epi16_mask(level, bit6);
    const __mmask32 m7 = _mm512_test_epi16_mask(level, bit7);
    const __m512i s = _mm512_mask_blend_epi16(m7, _mm512_mask_blend_epi16(m6, s0, s1),
                                              _mm512_mask_blend_epi16(m6, s2, s3));
    const __m512i normal = normal_pairs(hash_lanes(key), table);
    key = _mm512_add_epi32(key, step);
    const __m512i noise = _mm512_mulhrs_epi16(_mm512_slli_epi16(normal, 7), s);
    const __m512i v = _mm512_add_epi16(level, _mm512_sra_epi16(_mm512_add_epi16(noise, half), g));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(row + i),
                        _mm512_cvtusepi16_epi8(_mm512_max_epi16(v, zero)));
  }
  return i;
}

// The depth row from `from` in steps of 16; returns where it stopped.
LABMM_AVX512 int depth_avx512(std::uint16_t* out, const float* z_true, int from, int n,
                              const DepthRow& r) {
  const __m512i table = table_lanes();
  const __m512 scale = _mm512_set1_ps(r.scale);
  const __m512 k_sd = _mm512_set1_ps(r.k_sd);
  const __m512 thousand = _mm512_set1_ps(1000.0F);
  const __m512 half = _mm512_set1_ps(0.5F);
  const __m512i drop = _mm512_set1_epi32(static_cast<int>(r.drop_below));
  const __m512i lo_mm = _mm512_set1_epi32(100);
  const __m512i hi_mm = _mm512_set1_epi32(10000);
  const __m512i low_word = _mm512_set1_epi32(1);
  const std::uint32_t index0 = r.first + static_cast<std::uint32_t>(from);
  __m512i key = _mm512_add_epi32(
      _mm512_mullo_epi32(
          _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(index0)),
                           _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)),
          _mm512_set1_epi32(static_cast<int>(r.k0))),
      _mm512_set1_epi32(static_cast<int>(r.k1)));
  const __m512i step = _mm512_set1_epi32(static_cast<int>(16U * r.k0));
  int i = from;
  for (; i + 16 <= n; i += 16) {
    const __m512i h = hash_lanes(key);
    key = _mm512_add_epi32(key, step);
    // The low half's deviate, sign-extended from its 16-bit lane (vpmaddwd: low · 1 + high · 0).
    const __m512i normal = _mm512_madd_epi16(normal_pairs(h, table), low_word);
    const __m512 kn = _mm512_mul_ps(_mm512_cvtepi32_ps(normal), k_sd);
    const __m512 z = _mm512_mul_ps(_mm512_loadu_ps(z_true + i), scale);
    const __m512 zn = _mm512_add_ps(z, _mm512_mul_ps(_mm512_mul_ps(z, z), kn));
    const __m512i mm = _mm512_cvttps_epi32(_mm512_add_ps(_mm512_mul_ps(zn, thousand), half));
    const __m512i measured =
        _mm512_cvtepu16_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(out + i)));
    const __mmask16 keep = _mm512_test_epi32_mask(measured, measured) &
                           _mm512_cmpge_epu32_mask(_mm512_srli_epi32(h, 16), drop) &
                           _mm512_cmpge_epi32_mask(mm, lo_mm) & _mm512_cmple_epi32_mask(mm, hi_mm);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i),
                        _mm512_cvtepi32_epi16(_mm512_maskz_mov_epi32(keep, mm)));
  }
  return i;
}

#undef LABMM_AVX512

// ---- AVX2: the same operations, 16 colour values or 8 depth pixels per step (σ by level
// gathered from a 32-bit copy of the table: AVX2 has no word permute over 256 entries) ----

#define LABMM_AVX2 __attribute__((target("avx2")))

LABMM_AVX2 inline __m256i hash_lanes_avx2(__m256i x) {
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(kMix1)));
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 15));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(kMix2)));
  return _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
}

LABMM_AVX2 inline __m256i normal_pairs_avx2(__m256i h, __m256i table) {
  const __m256i nibble = _mm256_set1_epi8(0x0F);
  const __m256i lo = _mm256_and_si256(h, nibble);
  const __m256i hi = _mm256_and_si256(_mm256_srli_epi32(h, 4), nibble);
  const __m256i sum =
      _mm256_add_epi8(_mm256_shuffle_epi8(table, lo), _mm256_shuffle_epi8(table, hi));
  return _mm256_maddubs_epi16(_mm256_set1_epi8(1), sum);
}

LABMM_AVX2 __m256i table_lanes_avx2() {
  return _mm256_broadcastsi128_si256(
      _mm_loadu_si128(reinterpret_cast<const __m128i*>(kNormalTable.data())));
}

LABMM_AVX2 __m256i first_keys_avx2(std::uint32_t index0, std::uint32_t k0, std::uint32_t k1) {
  return _mm256_add_epi32(
      _mm256_mullo_epi32(_mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(index0)),
                                          _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)),
                         _mm256_set1_epi32(static_cast<int>(k0))),
      _mm256_set1_epi32(static_cast<int>(k1)));
}

LABMM_AVX2 int colour_avx2(std::uint8_t* row, int from, int n, const ColourRow& r,
                           const std::int32_t* sigma32) {
  const __m256i table = table_lanes_avx2();
  const __m256i a_row = _mm256_set1_epi32(r.a_row);
  const __m256i bias = _mm256_set1_epi32(r.bias_q);
  const __m128i ps = _mm_cvtsi32_si128(r.ps);
  const __m128i g = _mm_cvtsi32_si128(r.g);
  const __m256i half = _mm256_set1_epi16(static_cast<std::int16_t>(r.g > 0 ? 1 << (r.g - 1) : 0));
  const __m256i zero = _mm256_setzero_si256();
  const __m256i top = _mm256_set1_epi16(255);
  __m256i key = first_keys_avx2((r.first + static_cast<std::uint32_t>(from)) >> 1U, r.k0, r.k1);
  const __m256i step = _mm256_set1_epi32(static_cast<int>(8U * r.k0));
  int i = from;
  for (; i + 16 <= n; i += 16) {
    const __m256i in_lo =
        _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + i)));
    const __m256i in_hi =
        _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + i + 8)));
    const __m256i f_lo = _mm256_sub_epi32(
        a_row, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.column_c + i)));
    const __m256i f_hi = _mm256_sub_epi32(
        a_row, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.column_c + i + 8)));
    const __m256i t_lo =
        _mm256_sra_epi32(_mm256_add_epi32(_mm256_mullo_epi32(in_lo, f_lo), bias), ps);
    const __m256i t_hi =
        _mm256_sra_epi32(_mm256_add_epi32(_mm256_mullo_epi32(in_hi, f_hi), bias), ps);
    // The levels fit 16 bits (packs does not saturate them); packs is per 128-bit half.
    const __m256i t = _mm256_permute4x64_epi64(_mm256_packs_epi32(t_lo, t_hi), 0xD8);
    const __m256i level = _mm256_min_epi16(_mm256_max_epi16(t, zero), top);
    // σ by level: two 8-lane gathers; packs is per 128-bit half, the permute puts them in order.
    const __m256i s_lo =
        _mm256_i32gather_epi32(sigma32, _mm256_cvtepu16_epi32(_mm256_castsi256_si128(level)), 4);
    const __m256i s_hi = _mm256_i32gather_epi32(
        sigma32, _mm256_cvtepu16_epi32(_mm256_extracti128_si256(level, 1)), 4);
    const __m256i s = _mm256_permute4x64_epi64(_mm256_packs_epi32(s_lo, s_hi), 0xD8);
    const __m256i normal = normal_pairs_avx2(hash_lanes_avx2(key), table);
    key = _mm256_add_epi32(key, step);
    const __m256i noise = _mm256_mulhrs_epi16(_mm256_slli_epi16(normal, 7), s);
    const __m256i v = _mm256_add_epi16(level, _mm256_sra_epi16(_mm256_add_epi16(noise, half), g));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(row + i),
                     _mm_packus_epi16(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1)));
  }
  return i;
}

LABMM_AVX2 int depth_avx2(std::uint16_t* out, const float* z_true, int from, int n,
                          const DepthRow& r) {
  const __m256i table = table_lanes_avx2();
  const __m256 scale = _mm256_set1_ps(r.scale);
  const __m256 k_sd = _mm256_set1_ps(r.k_sd);
  const __m256 thousand = _mm256_set1_ps(1000.0F);
  const __m256 half = _mm256_set1_ps(0.5F);
  // Signed compares: h >> 16 ≤ 65535 and drop_below ≤ 65536, so x ≥ drop ⇔ x > drop − 1.
  const __m256i drop_1 = _mm256_set1_epi32(static_cast<int>(r.drop_below) - 1);
  const __m256i lo_mm = _mm256_set1_epi32(99);
  const __m256i hi_mm = _mm256_set1_epi32(10001);
  const __m256i zero = _mm256_setzero_si256();
  __m256i key = first_keys_avx2(r.first + static_cast<std::uint32_t>(from), r.k0, r.k1);
  const __m256i step = _mm256_set1_epi32(static_cast<int>(8U * r.k0));
  int i = from;
  for (; i + 8 <= n; i += 8) {
    const __m256i h = hash_lanes_avx2(key);
    key = _mm256_add_epi32(key, step);
    // The low half's deviate, sign-extended (vpmaddwd: low · 1 + high · 0).
    const __m256i normal = _mm256_madd_epi16(normal_pairs_avx2(h, table), _mm256_set1_epi32(1));
    const __m256 kn = _mm256_mul_ps(_mm256_cvtepi32_ps(normal), k_sd);
    const __m256 z = _mm256_mul_ps(_mm256_loadu_ps(z_true + i), scale);
    const __m256 zn = _mm256_add_ps(z, _mm256_mul_ps(_mm256_mul_ps(z, z), kn));
    const __m256i mm = _mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(zn, thousand), half));
    const __m256i measured =
        _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(out + i)));
    const __m256i keep = _mm256_andnot_si256(
        _mm256_cmpeq_epi32(measured, zero),
        _mm256_and_si256(
            _mm256_cmpgt_epi32(_mm256_srli_epi32(h, 16), drop_1),
            _mm256_and_si256(_mm256_cmpgt_epi32(mm, lo_mm), _mm256_cmpgt_epi32(hi_mm, mm))));
    const __m256i kept = _mm256_and_si256(mm, keep);
    _mm_storeu_si128(
        reinterpret_cast<__m128i*>(out + i),
        _mm_packus_epi32(_mm256_castsi256_si128(kept), _mm256_extracti128_si256(kept, 1)));
  }
  return i;
}

#undef LABMM_AVX2

}  // namespace

const std::array<float, 4096>& normal_quantiles() {
  static const std::array<float, 4096> kTable = [] {
    std::array<float, 4096> t{};
    for (std::size_t i = 0; i < t.size(); ++i) {
      // Φ(x) = p by bisection on erfc (monotone); 60 halvings reach double precision.
      const double p = (static_cast<double>(i) + 0.5) / 4096.0;
      double lo = -10.0;
      double hi = 10.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        const double cdf = 0.5 * std::erfc(-mid / std::sqrt(2.0));
        (cdf < p ? lo : hi) = mid;
      }
      t[i] = static_cast<float>(0.5 * (lo + hi));
    }
    return t;
  }();
  return kTable;
}

FastSensorNoise::Path FastSensorNoise::best_path() {
  static const Path kBest = [] {
    if (__builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx512bw") != 0) {
      return Path::kAvx512;
    }
    return __builtin_cpu_supports("avx2") != 0 ? Path::kAvx2 : Path::kPortable;
  }();
  return kBest;
}

const std::array<std::int8_t, 16>& FastSensorNoise::normal_table() {
  return kNormalTable;
}

FastSensorNoise::FastSensorNoise(const NoiseLevels& levels) : levels_(levels) {
  // The photometric shift: the largest (≤ 20: 2^-20 of the factor, 0.0003 DN at 255) that keeps
  // 255 · factor + bias + the rounding, and the factor's row and column parts, within int32
  // (ps = 20 up to gain ~7; the scenario allows 5).
  const double g = levels_.gain;
  const double v = levels_.vignetting;
  const double fmax = std::max({std::abs(g), std::abs(g * (1.0 - v)), std::abs(g * v)});
  photometric_shift_ = 20;
  while (photometric_shift_ > 1 &&
         (255.0 * fmax + std::abs(levels_.bias) + 2.0) * std::ldexp(1.0, photometric_shift_) +
                 512.0 >
             2147483647.0) {
    --photometric_shift_;
  }
  // σ by level in fixed point: the noise shift is the largest (≤ 12) that keeps the largest σ
  // within int16 (σ up to ~6000 DN; the scenario allows ~71).
  std::array<double, 256> sigma{};
  double sigma_max = 0.0;
  for (std::size_t l = 0; l < sigma.size(); ++l) {
    const double var = levels_.read_noise_dn * levels_.read_noise_dn +
                       levels_.shot_noise_gain * static_cast<double>(l);
    sigma[l] = std::sqrt(std::max(var, 0.0)) / kNormalSumSd;
    sigma_max = std::max(sigma_max, sigma[l]);
  }
  noise_shift_ = 12;
  while (noise_shift_ > 0 && sigma_max * std::ldexp(1.0, 8 + noise_shift_) > 32767.0) {
    --noise_shift_;
  }
  for (std::size_t l = 0; l < sigma.size(); ++l) {
    sigma_q_[l] = static_cast<std::int16_t>(
        std::min(std::lround(sigma[l] * std::ldexp(1.0, 8 + noise_shift_)), 32767L));
    sigma_q32_[l] = sigma_q_[l];
  }
}

void FastSensorNoise::build_vignette(int width, int height) {
  // As the renderer's vignetting: r² from the image centre over the half-diagonal's square; the
  // column's part of the factor, gain·v·(x − cx)²/r²max, per colour value of a row.
  const double cx = (width - 1) * 0.5;
  const double cy = (height - 1) * 0.5;
  const double r2max = cx * cx + cy * cy;
  const double unit = std::ldexp(1.0, photometric_shift_);
  column_c_.resize(static_cast<std::size_t>(width) * 3);
  for (int x = 0; x < width; ++x) {
    const double r2 = (x - cx) * (x - cx) / r2max;
    const auto c =
        static_cast<std::int32_t>(std::lround(levels_.gain * levels_.vignetting * r2 * unit));
    for (int k = 0; k < 3; ++k) {
      column_c_[static_cast<std::size_t>(x) * 3 + static_cast<std::size_t>(k)] = c;
    }
  }
  vignette_w_ = width;
  vignette_h_ = height;
}

void FastSensorNoise::apply(core::vision::RenderedFrame& frame, std::uint64_t seed) {
  const std::uint64_t kc = mix64(seed);
  const std::uint64_t kd = mix64(seed ^ 0xA5A5A5A5ULL);
  // The requested path, or the fastest this CPU has if that is slower.
  const Path path =
      static_cast<int>(requested_) >= static_cast<int>(best_path()) ? requested_ : best_path();
  const int w = frame.colour.cols;
  const int h = frame.colour.rows;
  if (vignette_w_ != w || vignette_h_ != h) {
    build_vignette(w, h);
  }
  const double cy = (h - 1) * 0.5;
  const double r2max = (w - 1) * 0.5 * (w - 1) * 0.5 + cy * cy;
  const double unit = std::ldexp(1.0, photometric_shift_);
  ColourRow r{};
  r.column_c = column_c_.data();
  r.ps = photometric_shift_;
  r.bias_q = static_cast<std::int32_t>(std::lround(levels_.bias * unit) +
                                       (1L << (photometric_shift_ - 1)));
  r.sigma_q = sigma_q_.data();
  r.g = noise_shift_;
  r.k0 = static_cast<std::uint32_t>(kc) | 1U;
  r.k1 = static_cast<std::uint32_t>(kc >> 32U);
  const int n = w * 3;
  for (int y = 0; y < h; ++y) {
    const double r2_row = (y - cy) * (y - cy) / r2max;
    r.a_row = static_cast<std::int32_t>(
        std::lround(levels_.gain * (1.0 - levels_.vignetting * r2_row) * unit));
    r.first = static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(n);
    std::uint8_t* row = frame.colour.ptr<std::uint8_t>(y);
    int i = 0;
    if (path != Path::kPortable) {
      // The vector paths start at an even value index (a pair's first value).
      i = std::min(static_cast<int>(r.first & 1U), n);
      colour_span(row, 0, i, r);
      i = path == Path::kAvx512 ? colour_avx512(row, i, n, r)
                                : colour_avx2(row, i, n, r, sigma_q32_.data());
    }
    colour_span(row, i, n, r);
  }
  if (!levels_.depth_noise && levels_.depth_dropout <= 0.0) {
    return;
  }
  const double k = levels_.depth_noise ? levels_.depth_subpixel /
                                             (levels_.depth_focal_px * levels_.depth_baseline_m)
                                       : 0.0;
  DepthRow d{};
  d.k_sd = static_cast<float>(k / kNormalSumSd);
  d.drop_below =
      static_cast<std::uint32_t>(std::ceil(std::clamp(levels_.depth_dropout, 0.0, 1.0) * 65536.0));
  d.scale = static_cast<float>(levels_.depth_noise ? 1.0 + levels_.depth_scale_bias : 1.0);
  d.k0 = static_cast<std::uint32_t>(kd) | 1U;
  d.k1 = static_cast<std::uint32_t>(kd >> 32U);
  const int dw = frame.depth_mm.cols;
  for (int y = 0; y < frame.depth_mm.rows; ++y) {
    d.first = static_cast<std::uint32_t>(y) * static_cast<std::uint32_t>(dw);
    std::uint16_t* out = frame.depth_mm.ptr<std::uint16_t>(y);
    const float* z_true = frame.depth_true_m.ptr<float>(y);
    const int i = path == Path::kAvx512 ? depth_avx512(out, z_true, 0, dw, d)
                  : path == Path::kAvx2 ? depth_avx2(out, z_true, 0, dw, d)
                                        : 0;
    depth_span(out, z_true, i, dw, d);
  }
}

}  // namespace labmm::drivers::sim::world
