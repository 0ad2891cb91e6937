#pragma once
// Direct refinement of a template → image homography, used after every coarse detection and as
// the tracker's per-frame update. The template (from the pyramid level nearest the image scale)
// is warped into the image by the current estimate, its contrast matched to the image inside the
// quadrilateral, and its strong corners are followed from the warped template to the image with
// pyramidal Lucas–Kanade. A RANSAC fit and a least-squares fit on the inliers give the new
// homography. Because every frame is aligned to the template itself, tracking does not drift,
// and an occluded corner or a wrong estimate shows up as points that do not follow.
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/detector_config.hpp"
#include "labmm/core/vision/planar_template.hpp"
#include "labmm/core/vision/robust_homography.hpp"

namespace labmm::core::vision {

// How a pass spends its time; every field only changes cost, never what is measured, except
// `compact_fit`, which minimises the same reprojection error with another (seeded) RANSAC.
// The defaults are the tracker branch's; `legacy()` is the refiner as main had it at 04dd8fd
// (the A/B peer of bench_tracker and bench_perception --baseline).
struct RefineOptions {
  // Warp the template under the (shrunk) quadrilateral only, in bands of rows as wide as it is
  // there, not over the whole LK region (its margin of 2^levels·10 px and the box's corners
  // outside the cover are filled with the image anyway): the same pixels. Implies
  // `fused_contrast` (the separate statistics read the whole region).
  bool warp_cover_only = true;
  // Contrast statistics, gain/bias and the fill with the image in one pass over that box
  // (cv::meanStdDev ×2, convertTo, bitwise_not and a masked copy over the whole region before).
  bool fused_contrast = true;
  // RobustHomography instead of cv::findHomography (RANSAC + LM, then two least-squares refits).
  bool compact_fit = true;

  // LK's stopping rule per pyramid level: a step below lk_epsilon_px, or lk_max_iterations.
  double lk_epsilon_px = 0.02;
  int lk_max_iterations = 12;

  static RefineOptions legacy() { return {false, false, false, 0.02, 12}; }
};

struct RefineResult {
  bool ok = false;
  cv::Matx33d h = cv::Matx33d::eye();
  int tried = 0;        // template points inside the image
  int followed = 0;     // points LK followed
  int confirmed = 0;    // points that followed and agree with h
  double ncc = 0.0;     // zero-mean normalised correlation inside the quadrilateral
  double rms_px = 0.0;  // residual of the confirmed points
};

class HomographyRefiner {
 public:
  HomographyRefiner(const PlanarTemplate& tpl, const DetectorConfig& config);

  // `grey` is the full-resolution 8-bit image (grey, or BGR/BGRA: then only the region the pass
  // reads is converted). `lk_levels`: pyramid levels above the image
  // (0 = none), enough to cover the error of `h_initial` (2^levels × 7 px).
  // `with_ncc`: also measure the correlation after the last iteration (detection's gate).
  RefineResult refine(const cv::Mat& grey, const cv::Matx33d& h_initial, int lk_levels,
                      int iterations, bool with_ncc = true);
  // The same, with pixels known not to show the cover (`occluded`: CV_8U, image size, nonzero =
  // a closer surface, e.g. found in the depth) left out of the contrast match, the points and
  // the correlation. Points next to an occluder otherwise follow its edge and bend the fit.
  RefineResult refine(const cv::Mat& grey, const cv::Matx33d& h_initial, int lk_levels,
                      int iterations, bool with_ncc, const cv::Mat& occluded);
  // The same with at most `max_points` template points (> 0, ≤ DetectorConfig::max_track_points;
  // spread over the cover as many as that allows): the tracker's, whose LK cost follows them.
  RefineResult refine(const cv::Mat& grey, const cv::Matx33d& h_initial, int lk_levels,
                      int iterations, bool with_ncc, const cv::Mat& occluded, int max_points);

  // How the passes run (the detector's and the tracker's); see RefineOptions.
  void set_options(const RefineOptions& options) { options_ = options; }
  const RefineOptions& options() const { return options_; }

  // The confirmed pairs of the last refine() (template pixels, image pixels).
  const std::vector<cv::Point2f>& template_points() const { return inlier_template_; }
  const std::vector<cv::Point2f>& image_points() const { return inlier_image_; }

 private:
  bool iterate(const cv::Mat& grey, cv::Matx33d& h, int lk_levels, RefineResult& r,
               bool compute_ncc, const cv::Mat& occluded, int max_points);

  // The warped template (gain/bias matched) under the mask, the image elsewhere in the region,
  // from statistics over the mask; false when either side is flat (nothing to align).
  bool contrast_fused(const cv::Mat& scene);
  bool contrast_legacy(const cv::Mat& scene);

  const PlanarTemplate* tpl_;
  DetectorConfig config_;
  RefineOptions options_;
  RobustHomography fit_;
  std::vector<cv::Mat> pyramid_;           // template levels 0..n (pyrDown)
  std::vector<cv::Point2f> track_points_;  // template level-0 pixels, strongest first
  // Reused buffers: the refine runs every frame, and large buffers returned to the OS each
  // frame cost more than the work (glibc trims them).
  cv::Mat warped_;
  cv::Mat warped_norm_;
  cv::Mat scene_grey_;
  std::vector<cv::Rect> bands_;  // where warped_ holds the template (region pixels)
  cv::Mat mask_;
  cv::Mat outside_;
  std::vector<cv::Point2f> roi_points_;
  std::vector<cv::Point2f> roi_next_;
  std::vector<cv::Point2f> src_;
  std::vector<cv::Point2f> dst_;
  std::vector<unsigned char> status_;
  std::vector<float> err_;
  std::vector<unsigned char> inlier_mask_;
  std::vector<int> cell_owner_;
  std::vector<cv::Point2f> inlier_template_;
  std::vector<cv::Point2f> inlier_image_;
  std::vector<float> residuals_;
};

}  // namespace labmm::core::vision
