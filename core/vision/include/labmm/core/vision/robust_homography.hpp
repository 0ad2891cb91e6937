#pragma once
// A robust homography fit for the refiner's point pairs (template pixels → image pixels), with
// every buffer a member and every matrix fixed-size: RANSAC on 4-point samples from a generator
// reseeded per call (the same pairs, the same result), then a Levenberg–Marquardt minimisation
// of the squared reprojection error in the image over the best sample's inliers — the cost
// cv::findHomography's LM minimises, on the inliers it would take. Why not cv::findHomography:
// on the ≈ 150 LK pairs of a tracked frame, almost all inliers, its RANSAC + LM and the two
// least-squares refits after it took 0.39 ms of a 2.0 ms pose update (bench_tracker), mostly
// in generic cv::Mat machinery around 8×8 problems.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace labmm::core::vision {

class RobustHomography {
 public:
  // RANSAC with an inlier threshold of `threshold_px` (image pixels), adaptive iteration count
  // for `confidence`, at most `max_iterations` samples; then the least-squares fit on the best
  // sample's inliers. `inliers[i]` != 0 marks pair i. false: fewer than 4
  // pairs, or no sample gave a model.
  bool fit(const std::vector<cv::Point2f>& src, const std::vector<cv::Point2f>& dst,
           double threshold_px, int max_iterations, double confidence,
           std::vector<unsigned char>& inliers, cv::Matx33d& h);

  // Least squares on all pairs (Gauss–Newton on the reprojection error), starting from `h`.
  // false (h unchanged) when fewer than 4 pairs or the normal equations are singular.
  bool refine(const std::vector<cv::Point2f>& src, const std::vector<cv::Point2f>& dst,
              cv::Matx33d& h);

 private:
  // Pairs in normalised coordinates (centroid 0, mean distance √2 in each set), where the
  // 4-point solves and the normal equations are well conditioned.
  void normalise(const std::vector<cv::Point2f>& src, const std::vector<cv::Point2f>& dst);
  int count_inliers(const cv::Matx33d& hn, double thr2_n, std::vector<unsigned char>* mask) const;
  bool gauss_newton(const std::vector<unsigned char>* use, cv::Matx33d& hn) const;
  cv::Matx33d denormalise(const cv::Matx33d& hn) const;
  cv::Matx33d normalise_h(const cv::Matx33d& h) const;

  std::vector<cv::Point2d> ns_;
  std::vector<cv::Point2d> nd_;
  std::vector<unsigned char> mask_;
  cv::Matx33d ts_ = cv::Matx33d::eye();  // src → normalised src
  cv::Matx33d td_ = cv::Matx33d::eye();  // dst → normalised dst
  double dst_scale_ = 1.0;               // normalised dst units per image pixel
};

}  // namespace labmm::core::vision
