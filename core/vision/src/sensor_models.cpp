// The sensor half of the renderer: a colour camera's optics and noise, and a D435-like depth
// imager. All randomness from SeededRng, so a seed gives the same bytes everywhere.
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/seeded_rng.hpp"

namespace labmm::core::vision {

void apply_photometric(const PhotometricModel& m, std::uint64_t seed, cv::Mat& colour) {
  if (m.blur_sigma_px > 0.05) {
    cv::GaussianBlur(colour, colour, cv::Size(0, 0), m.blur_sigma_px);
  }
  if (m.motion_blur_px >= 1.0) {
    // A line kernel: the exposure integrates the image along the motion.
    const int len = static_cast<int>(std::ceil(m.motion_blur_px));
    const int size = 2 * (len / 2) + 3;
    cv::Mat k = cv::Mat::zeros(size, size, CV_32F);
    const double a = m.motion_blur_angle_deg * 3.141592653589793 / 180.0;
    const int steps = 8 * len;
    for (int i = 0; i <= steps; ++i) {
      const double t = (static_cast<double>(i) / steps - 0.5) * m.motion_blur_px;
      const int x = static_cast<int>(std::lround(size / 2 + t * std::cos(a)));
      const int y = static_cast<int>(std::lround(size / 2 + t * std::sin(a)));
      if (x >= 0 && y >= 0 && x < size && y < size) {
        k.at<float>(y, x) += 1.0F;
      }
    }
    k /= cv::sum(k)[0];
    cv::filter2D(colour, colour, -1, k);
  }
  const int w = colour.cols;
  const int h = colour.rows;
  const double cx = (w - 1) * 0.5;
  const double cy = (h - 1) * 0.5;
  const double r2max = cx * cx + cy * cy;
  SeededRng rng(seed);
  const bool noisy = m.read_noise_dn > 0.0 || m.shot_noise_gain > 0.0;
  for (int y = 0; y < h; ++y) {
    auto* row = colour.ptr<cv::Vec3f>(y);
    for (int x = 0; x < w; ++x) {
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max;
      const double vig = 1.0 - m.vignetting * r2;
      for (int c = 0; c < 3; ++c) {
        double v = static_cast<double>(row[x][c]) * vig * m.gain + m.bias;
        if (noisy) {
          const double var =
              m.read_noise_dn * m.read_noise_dn + m.shot_noise_gain * std::max(v, 0.0);
          v += std::sqrt(var) * rng.normal();
        }
        row[x][c] = static_cast<float>(std::clamp(v, 0.0, 255.0));
      }
    }
  }
}

void apply_depth_model(const DepthModel& m, std::uint64_t seed, const cv::Mat& depth_true_m,
                       cv::Mat& depth_mm) {
  const int w = depth_true_m.cols;
  const int h = depth_true_m.rows;
  depth_mm.create(h, w, CV_16UC1);
  SeededRng rng(seed);
  std::vector<unsigned char> invalid(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    const auto* zr = depth_true_m.ptr<float>(y);
    auto* out = depth_mm.ptr<std::uint16_t>(y);
    std::fill(invalid.begin(), invalid.end(), 0);
    if (m.edge_band_px > 0) {
      // A stereo pair cannot match beside a depth edge: the background left of a nearer surface
      // is seen by one imager only (the D435's shadow band), and the edge pixels mix depths.
      for (int x = 0; x + 1 < w; ++x) {
        const float z0 = zr[x];
        const float z1 = zr[x + 1];
        const float jump = std::max(0.01F, 0.03F * std::min(z0, z1));
        if (std::abs(z0 - z1) > jump) {
          invalid[static_cast<std::size_t>(x)] = 1;
          invalid[static_cast<std::size_t>(x + 1)] = 1;
          if (z1 < z0) {  // a nearer surface starts at x + 1: the shadow lies to its left
            for (int k = 1; k < m.edge_band_px && x - k >= 0; ++k) {
              invalid[static_cast<std::size_t>(x - k)] = 1;
            }
          }
        }
      }
    }
    for (int x = 0; x < w; ++x) {
      double z = zr[x];
      if (m.noise) {
        z *= 1.0 + m.scale_bias;
        const double sigma = z * z * m.subpixel / (m.focal_px * m.baseline_m);
        z += sigma * rng.normal();
      }
      const bool dropped = m.dropout > 0.0 && rng.chance(m.dropout);
      if (invalid[static_cast<std::size_t>(x)] != 0 || dropped || !(z > 0.1) || z > 10.0) {
        out[x] = 0;
      } else {
        out[x] = static_cast<std::uint16_t>(std::lround(z * 1000.0));
      }
    }
  }
}

}  // namespace labmm::core::vision
