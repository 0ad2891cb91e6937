#pragma once
// The camera model's Gaussian blur of an 8-bit BGR image, one row at a time as the renderer
// produces the rows (so each row is blurred while it is still in the cache, and no second image
// is streamed through memory), giving cv::GaussianBlur's bytes (its fixed-point 8-bit path:
// taps = round(6σ + 1) | 1, Q8 taps rounded with error diffusion from the outside in, the
// horizontal sums kept exact in 16 bits, the vertical ones in 32, rounded half up; reflect-101
// borders). Rows go in top to bottom; row y is final once row y + radius went in (or at finish).
// Internal to drivers/sim/world.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace labmm::drivers::sim::world {

class RowBlur {
 public:
  static constexpr int kMaxTaps = 31;

  // For σ (pixels) over w × h BGR images; false when this blur cannot do it (the kernel is
  // wider than kMaxTaps or than the image allows), and the caller blurs the whole image instead.
  // Reuses its buffers when nothing changed.
  bool configure(double sigma_px, int w, int h);

  // Row y of `image` (CV_8UC3, the configured size) is complete: blur it horizontally into the
  // ring and write every row whose vertical neighbours are all in, in place.
  void push(cv::Mat& image, int y);

  // The rows left after the last push (the bottom radius rows).
  void finish(cv::Mat& image);

  // Off: the vertical half runs the plain x86-64 code even where AVX2 is there (for the test
  // that both give the same bytes).
  void set_vector(bool on) { vector_ = on; }

  // The Q8 taps (for the test that they are OpenCV's).
  const std::vector<std::uint16_t>& taps() const { return taps_; }

 private:
  void vertical(cv::Mat& image, int y);
  const std::uint16_t* ring_row(int y) const;

  std::vector<std::uint16_t> taps_;
  std::vector<std::uint16_t> ring_;  // (2·radius + 1) rows of 3·w horizontal sums (Q8)
  double sigma_ = -1.0;
  int radius_ = 0;
  int w_ = 0;
  int h_ = 0;
  bool vector_ = true;
};

}  // namespace labmm::drivers::sim::world
