#include "row_blur.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <immintrin.h>

namespace labmm::drivers::sim::world {

namespace {

// A row's horizontal sums of the taps over [i0, i1) of the 3·w values (interior pixels: every
// neighbour inside the row). Tap pairs outer (the taps are symmetric: the two neighbours at
// distance d are added first), the values inner: each pass is a plain multiply-add that
// vectorises in 16-bit lanes (a pair's product may wrap; the total, ≤ 255·256, does not, and
// wrapping sums are exact modulo 2¹⁶).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void horizontal_interior(
    const unsigned char* __restrict in, std::uint16_t* __restrict out, int i0, int i1,
    const std::uint16_t* __restrict taps, int n) {
  const int r = n / 2;
  {
    const std::uint16_t k = taps[r];
    for (int i = i0; i < i1; ++i) {
      out[i] = static_cast<std::uint16_t>(k * in[i]);
    }
  }
  for (int d = 1; d <= r; ++d) {
    const unsigned char* left = in - 3 * d;
    const unsigned char* right = in + 3 * d;
    const std::uint16_t k = taps[r - d];
    for (int i = i0; i < i1; ++i) {
      out[i] = static_cast<std::uint16_t>(out[i] + k * (left[i] + right[i]));
    }
  }
}

// The vertical sums of n ring rows (Q8 · Q8 = Q16 in 32 bits), rounded half up to 8 bits, over
// values [i0, m).
void vertical_scalar(const std::uint16_t* const* rows, const std::uint16_t* taps, int n,
                     unsigned char* out, int i0, int m) {
  for (int i = i0; i < m; ++i) {
    std::uint32_t sum = 1U << 15U;
    for (int j = 0; j < n; ++j) {
      sum += static_cast<std::uint32_t>(taps[j]) * rows[j][i];
    }
    // ≤ 255·2¹⁶ + 2¹⁵ (the taps sum to 1): the shift never exceeds 255.
    out[i] = static_cast<unsigned char>(sum >> 16U);
  }
}

// The same sums 32 values at a time in 16-bit lanes: with h = 256·hi + lo (hi, lo ≤ 255) and the
// taps summing to 256, A = Σ k·hi and B = Σ k·lo are ≤ 65280 each, and
// (256·A + B + 2¹⁵) >> 16 = (A + 128 + (B >> 8)) >> 8 exactly (the dropped B & 255 cannot carry
// past a multiple of 256), which stays below 2¹⁶ because 256·A + B ≤ 255·2¹⁶. Returns the first
// value it left to vertical_scalar.
__attribute__((target("avx2"))) int vertical_avx2(const std::uint16_t* const* rows,
                                                  const std::uint16_t* taps, int n,
                                                  unsigned char* out, int m) {
  const __m256i low = _mm256_set1_epi16(0xFF);
  const __m256i half = _mm256_set1_epi16(128);
  int i = 0;
  for (; i + 32 <= m; i += 32) {
    __m256i a0 = _mm256_setzero_si256();
    __m256i b0 = _mm256_setzero_si256();
    __m256i a1 = _mm256_setzero_si256();
    __m256i b1 = _mm256_setzero_si256();
    // The taps are symmetric: rows j and n − 1 − j are summed first (the 16-bit sums may wrap
    // on the way; the total does not, and wrapping sums are exact modulo 2¹⁶).
    const int c = n / 2;
    for (int j = 0; j < c; ++j) {
      const __m256i k = _mm256_set1_epi16(static_cast<short>(taps[j]));
      const auto* p = reinterpret_cast<const __m256i*>(rows[j] + i);
      const auto* q = reinterpret_cast<const __m256i*>(rows[n - 1 - j] + i);
      const __m256i p0 = _mm256_loadu_si256(p);
      const __m256i q0 = _mm256_loadu_si256(q);
      const __m256i p1 = _mm256_loadu_si256(p + 1);
      const __m256i q1 = _mm256_loadu_si256(q + 1);
      const __m256i hi0 = _mm256_add_epi16(_mm256_srli_epi16(p0, 8), _mm256_srli_epi16(q0, 8));
      const __m256i lo0 = _mm256_add_epi16(_mm256_and_si256(p0, low), _mm256_and_si256(q0, low));
      const __m256i hi1 = _mm256_add_epi16(_mm256_srli_epi16(p1, 8), _mm256_srli_epi16(q1, 8));
      const __m256i lo1 = _mm256_add_epi16(_mm256_and_si256(p1, low), _mm256_and_si256(q1, low));
      a0 = _mm256_add_epi16(a0, _mm256_mullo_epi16(hi0, k));
      b0 = _mm256_add_epi16(b0, _mm256_mullo_epi16(lo0, k));
      a1 = _mm256_add_epi16(a1, _mm256_mullo_epi16(hi1, k));
      b1 = _mm256_add_epi16(b1, _mm256_mullo_epi16(lo1, k));
    }
    {
      const __m256i k = _mm256_set1_epi16(static_cast<short>(taps[c]));
      const auto* src = reinterpret_cast<const __m256i*>(rows[c] + i);
      const __m256i h0 = _mm256_loadu_si256(src);
      const __m256i h1 = _mm256_loadu_si256(src + 1);
      a0 = _mm256_add_epi16(a0, _mm256_mullo_epi16(_mm256_srli_epi16(h0, 8), k));
      b0 = _mm256_add_epi16(b0, _mm256_mullo_epi16(_mm256_and_si256(h0, low), k));
      a1 = _mm256_add_epi16(a1, _mm256_mullo_epi16(_mm256_srli_epi16(h1, 8), k));
      b1 = _mm256_add_epi16(b1, _mm256_mullo_epi16(_mm256_and_si256(h1, low), k));
    }
    const __m256i r0 = _mm256_srli_epi16(
        _mm256_add_epi16(a0, _mm256_add_epi16(_mm256_srli_epi16(b0, 8), half)), 8);
    const __m256i r1 = _mm256_srli_epi16(
        _mm256_add_epi16(a1, _mm256_add_epi16(_mm256_srli_epi16(b1, 8), half)), 8);
    // packus interleaves the 128-bit lanes: [r0 lo, r1 lo, r0 hi, r1 hi] → in order.
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi16(r0, r1), 0xD8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), packed);
  }
  return i;
}

int reflect101(int x, int n) {
  if (x < 0) {
    return -x;
  }
  return x >= n ? 2 * (n - 1) - x : x;
}

// OpenCV's Q8 taps for σ: the sampled Gaussian normalised to 1 (as getGaussianKernel in double),
// the outer half rounded with the rounding error carried inwards, the centre the remainder.
std::vector<std::uint16_t> gaussian_taps(int n, double sigma) {
  const int c = (n - 1) / 2;
  std::vector<double> v(static_cast<std::size_t>(c));
  const double scale2 = -0.125 / (sigma * sigma);
  double sum = 0.0;
  for (int i = 0, x = 1 - n; i < c; ++i, x += 2) {
    v[static_cast<std::size_t>(i)] = std::exp(static_cast<double>(x * x) * scale2);
    sum += v[static_cast<std::size_t>(i)];
  }
  sum = sum * 2.0 + 1.0;
  const double mul = 1.0 / sum;
  std::vector<std::uint16_t> taps(static_cast<std::size_t>(n));
  double err = 0.0;
  int total = 0;
  for (int i = 0; i < c; ++i) {
    const double adj = v[static_cast<std::size_t>(i)] * mul * 256.0 + err;
    const auto q = static_cast<int>(std::lround(adj));
    err = adj - q;
    taps[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(q);
    taps[static_cast<std::size_t>(n - 1 - i)] = static_cast<std::uint16_t>(q);
    total += 2 * q;
  }
  taps[static_cast<std::size_t>(c)] = static_cast<std::uint16_t>(256 - total);
  return taps;
}

}  // namespace

bool RowBlur::configure(double sigma_px, int w, int h) {
  if (sigma_px == sigma_ && w == w_ && h == h_) {
    return radius_ > 0;
  }
  sigma_ = sigma_px;
  w_ = w;
  h_ = h;
  // OpenCV's size for 8-bit images: round(σ·3·2 + 1), made odd.
  const int n = static_cast<int>(std::lround(sigma_px * 6.0 + 1.0)) | 1;
  radius_ = 0;
  if (!(sigma_px > 0.0) || n > kMaxTaps || w <= n || h <= n) {
    return false;
  }
  radius_ = n / 2;
  taps_ = gaussian_taps(n, sigma_px);
  ring_.assign(static_cast<std::size_t>(n) * 3 * static_cast<std::size_t>(w), 0);
  return true;
}

const std::uint16_t* RowBlur::ring_row(int y) const {
  const int n = 2 * radius_ + 1;
  return ring_.data() +
         static_cast<std::size_t>(reflect101(y, h_) % n) * 3 * static_cast<std::size_t>(w_);
}

void RowBlur::push(cv::Mat& image, int y) {
  const int n = 2 * radius_ + 1;
  const int m = 3 * w_;
  const unsigned char* in = image.ptr<unsigned char>(y);
  std::uint16_t* out = ring_.data() + static_cast<std::size_t>(y % n) * static_cast<std::size_t>(m);
  horizontal_interior(in, out, 3 * radius_, m - 3 * radius_, taps_.data(), n);
  // The radius pixels at either end, their neighbours reflected.
  for (int x = 0; x < w_; ++x) {
    if (x == radius_ && w_ - radius_ > radius_) {
      x = w_ - radius_;
    }
    for (int ch = 0; ch < 3; ++ch) {
      unsigned sum = 0;
      for (int j = 0; j < n; ++j) {
        sum += taps_[static_cast<std::size_t>(j)] * in[3 * reflect101(x + j - radius_, w_) + ch];
      }
      out[3 * x + ch] = static_cast<std::uint16_t>(sum);
    }
  }
  if (y >= radius_) {
    vertical(image, y - radius_);
  }
}

void RowBlur::finish(cv::Mat& image) {
  for (int y = std::max(0, h_ - radius_); y < h_; ++y) {
    vertical(image, y);
  }
}

void RowBlur::vertical(cv::Mat& image, int y) {
  std::array<const std::uint16_t*, kMaxTaps> rows{};
  const int n = 2 * radius_ + 1;
  for (int j = 0; j < n; ++j) {
    rows[static_cast<std::size_t>(j)] = ring_row(y + j - radius_);
  }
  unsigned char* out = image.ptr<unsigned char>(y);
  static const bool kAvx2 = __builtin_cpu_supports("avx2") != 0;
  const int done = kAvx2 && vector_ ? vertical_avx2(rows.data(), taps_.data(), n, out, 3 * w_) : 0;
  vertical_scalar(rows.data(), taps_.data(), n, out, done, 3 * w_);
}

}  // namespace labmm::drivers::sim::world
