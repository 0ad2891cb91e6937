// FastSensorNoise's AVX-512 (F + BW) path: 32 colour values or 16 depth pixels per step.
// GCC 12's AVX-512 headers start some intrinsics from a self-initialised "undefined" vector,
// which -Wuninitialized reports where they inline (a known false positive of those headers).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include "sensor_noise_kernels.hpp"

#define LABMM_AVX512 __attribute__((target("avx512f,avx512bw")))

namespace labmm::drivers::sim::world::noise {

namespace {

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

}  // namespace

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

}  // namespace labmm::drivers::sim::world::noise

#undef LABMM_AVX512
