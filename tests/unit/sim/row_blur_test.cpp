// The renderer's row-at-a-time Gaussian blur against cv::GaussianBlur (8-bit BGR, σ given, the
// size from σ, reflect-101 borders): the same bytes, for the camera model's σ and others, on
// seeded random images and on a hard edge, by its AVX2 and its plain path; and the σ it declines
// (the caller falls back).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "labmm/test/test_options.hpp"
#include "row_blur.hpp"

namespace sw = labmm::drivers::sim::world;

namespace {

cv::Mat row_blurred(cv::Mat image, double sigma, bool vector) {
  sw::RowBlur blur;
  blur.set_vector(vector);
  EXPECT_TRUE(blur.configure(sigma, image.cols, image.rows));
  for (int y = 0; y < image.rows; ++y) {
    blur.push(image, y);
  }
  blur.finish(image);
  return image;
}

// The larger difference of the vector and the plain path from OpenCV's.
double max_diff(const cv::Mat& image, double sigma) {
  cv::Mat reference;
  cv::GaussianBlur(image, reference, cv::Size(0, 0), sigma);
  return std::max(cv::norm(row_blurred(image.clone(), sigma, true), reference, cv::NORM_INF),
                  cv::norm(row_blurred(image.clone(), sigma, false), reference, cv::NORM_INF));
}

}  // namespace

TEST(RowBlur, GivesOpenCvsBytesOnRandomImages) {
  cv::setNumThreads(1);
  std::mt19937_64 rng(labmm::test::seed());
  std::uniform_int_distribution<int> size(40, 700);
  const std::uint64_t cases = labmm::test::case_count(12);
  const double sigmas[] = {0.3, 0.6, 0.75, 1.0, 1.4, 2.2, 4.0};
  for (std::uint64_t i = 0; i < cases; ++i) {
    cv::Mat image(size(rng) / 2 + 20, size(rng), CV_8UC3);
    cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(256));
    for (const double sigma : sigmas) {
      EXPECT_EQ(max_diff(image, sigma), 0.0)
          << "case " << i << " " << image.cols << "x" << image.rows << " sigma " << sigma;
    }
  }
}

TEST(RowBlur, GivesOpenCvsBytesAtAnEdgeAndAtTheBorders) {
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(20, 40, 60));
  image(cv::Rect(0, 0, 321, 480)).setTo(cv::Scalar(250, 200, 128));
  image.row(0).setTo(cv::Scalar(255, 0, 255));
  image.col(639).setTo(cv::Scalar(0, 255, 0));
  for (const double sigma : {0.6, 1.0, 2.5}) {
    EXPECT_EQ(max_diff(image, sigma), 0.0) << "sigma " << sigma;
  }
}

TEST(RowBlur, TheCameraModelsTapsAreOpenCvsAndWideKernelsAreDeclined) {
  sw::RowBlur blur;
  ASSERT_TRUE(blur.configure(0.6, 640, 480));
  ASSERT_EQ(blur.taps().size(), 5U);
  // exp(−x²/(2·0.36)) normalised, in Q8: 0.0026, 0.1656, 0.6638 → 1, 42, 170.
  EXPECT_EQ(blur.taps()[0], 1);
  EXPECT_EQ(blur.taps()[1], 42);
  EXPECT_EQ(blur.taps()[2], 170);
  EXPECT_FALSE(blur.configure(6.0, 640, 480));  // 37 taps > kMaxTaps
  EXPECT_FALSE(blur.configure(1.0, 6, 480));    // narrower than the kernel
  EXPECT_FALSE(blur.configure(0.0, 640, 480));
}
