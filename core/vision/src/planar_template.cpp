#include "labmm/core/vision/planar_template.hpp"

#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace labmm::core::vision {

PlanarTemplate::PlanarTemplate(std::string name, const cv::Mat& image, double width_m,
                               double height_m)
    : name_(std::move(name)), width_m_(width_m), height_m_(height_m) {
  if (image.empty() || image.cols < 16 || image.rows < 16) {
    throw std::invalid_argument("template image '" + name_ + "' is empty or smaller than 16×16");
  }
  if (!(width_m > 0.0) || !(height_m > 0.0)) {
    throw std::invalid_argument("template '" + name_ + "': metric size must be positive");
  }
  if (image.channels() == 3) {
    cv::cvtColor(image, grey_, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey_, cv::COLOR_BGRA2GRAY);
  } else {
    grey_ = image.clone();
  }
  if (grey_.depth() != CV_8U) {
    throw std::invalid_argument("template '" + name_ + "': 8-bit image expected");
  }
}

cv::Matx33d PlanarTemplate::pixels_to_metres() const {
  const double sx = width_m_ / grey_.cols;
  const double sy = height_m_ / grey_.rows;
  const double cu = (grey_.cols - 1) * 0.5;
  const double cv = (grey_.rows - 1) * 0.5;
  return {sx, 0.0, -cu * sx, 0.0, -sy, cv * sy, 0.0, 0.0, 1.0};
}

cv::Point2d PlanarTemplate::to_metres(const cv::Point2d& px) const {
  const double sx = width_m_ / grey_.cols;
  const double sy = height_m_ / grey_.rows;
  return {(px.x - (grey_.cols - 1) * 0.5) * sx, -(px.y - (grey_.rows - 1) * 0.5) * sy};
}

std::array<cv::Point2d, 4> PlanarTemplate::corner_pixels() const {
  const double w = grey_.cols - 1.0;
  const double h = grey_.rows - 1.0;
  return {cv::Point2d{0.0, 0.0}, cv::Point2d{w, 0.0}, cv::Point2d{w, h}, cv::Point2d{0.0, h}};
}

}  // namespace labmm::core::vision
