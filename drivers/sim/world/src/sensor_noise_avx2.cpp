// FastSensorNoise's AVX2 path: 16 colour values or 8 depth pixels per step (σ by level gathered
// from a 32-bit copy of the table: AVX2 has no word permute over 256 entries).
#include <immintrin.h>

#include "sensor_noise_kernels.hpp"

#define LABMM_AVX2 __attribute__((target("avx2")))

namespace labmm::drivers::sim::world::noise {

namespace {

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

}  // namespace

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

}  // namespace labmm::drivers::sim::world::noise

#undef LABMM_AVX2
