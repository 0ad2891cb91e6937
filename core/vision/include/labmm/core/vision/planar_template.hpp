#pragma once
// A planar object to detect: a template image (its cover) and the metric size of the whole image.
// Template pixel (u, v) — OpenCV's convention, pixel centres at integers, so the image spans
// [−½, w−½] × [−½, h−½] — maps to the object plane (metres, z = 0) by
//   x = (u − (w−1)/2)·W/w,  y = −(v − (h−1)/2)·H/h,
// so the origin is the image's centre, x points to the middle of the right edge and y to the
// middle of the top edge (the source's object frame).
#include <array>
#include <string>

#include <opencv2/core.hpp>

namespace labmm::core::vision {

class PlanarTemplate {
 public:
  // `image` grey or BGR (stored grey); width_m, height_m > 0.
  PlanarTemplate(std::string name, const cv::Mat& image, double width_m, double height_m);

  const std::string& name() const { return name_; }
  const cv::Mat& grey() const { return grey_; }
  int width_px() const { return grey_.cols; }
  int height_px() const { return grey_.rows; }
  double width_m() const { return width_m_; }
  double height_m() const { return height_m_; }

  // Template pixels → object-plane metres (homogeneous, 3×3): the A of H = K [r1 r2 t] A.
  cv::Matx33d pixels_to_metres() const;
  cv::Point2d to_metres(const cv::Point2d& px) const;
  // (0, 0), (w−1, 0), (w−1, h−1), (0, h−1): the corner order of every output.
  std::array<cv::Point2d, 4> corner_pixels() const;

 private:
  std::string name_;
  cv::Mat grey_;
  double width_m_;
  double height_m_;
};

}  // namespace labmm::core::vision
