#include "depth_test_rows.hpp"

// GCC 12 warns that the AVX-512 intrinsics' own undefined pass-through values may be used
// uninitialised (they are masked off).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

namespace labmm::drivers::sim::world::raster {

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void background_row(
    float* __restrict row, int us, int ue, double c, double a0, double far) {
  for (int u = us; u <= ue; ++u) {
    const double iz = c + a0 * u;
    row[u] = static_cast<float>(iz > far ? iz : far);
  }
}

namespace {

// The plain z-test. Texture and id come later, once per pixel, from the owner.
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

}  // namespace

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

}  // namespace labmm::drivers::sim::world::raster
