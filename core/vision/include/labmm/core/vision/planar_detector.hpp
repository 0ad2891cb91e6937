#pragma once
// Detection of planar templates in one RGB-D frame: features on a downscaled copy of the image,
// matching against each template's index, a RANSAC/USAC homography, the gates, the direct
// refinement at full resolution, and the pose. Buffers are members and reused frame to frame.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/camera_intrinsics.hpp"
#include "labmm/core/vision/detection.hpp"
#include "labmm/core/vision/detector_config.hpp"
#include "labmm/core/vision/feature_matcher.hpp"
#include "labmm/core/vision/homography_refiner.hpp"
#include "labmm/core/vision/planar_template.hpp"
#include "labmm/core/vision/seeded_rng.hpp"

namespace labmm::core::vision {

// One frame as perception sees it: colour (BGR or grey, 8-bit) and optional aligned depth.
struct FrameView {
  cv::Mat image;  // CV_8UC3 (BGR) or CV_8UC1
  cv::Mat depth;  // CV_16UC1, same size, or empty
  double depth_unit_m = 0.001;
  CameraIntrinsics camera;
};

// A template's keypoints and descriptors as the extractor finds them on its grey image, before
// the detector's own selection (min_feature_image_px). Extracting them is most of the cost of
// add_template (SIFT on the whole template); the search index built from them is cheap but
// depends on the seed, so features can be cached and reused across detectors, the index not.
struct TemplateFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // one row per keypoint
};

class PlanarDetector {
 public:
  explicit PlanarDetector(DetectorConfig config = {});

  // Returns the template's index. Features and the search index are built here, once.
  int add_template(const PlanarTemplate& tpl);
  // The same from features already extracted (by extract_template_features of a detector with
  // the same template_extraction_key(), on the same image): bit-identical to add_template(tpl).
  int add_template(const PlanarTemplate& tpl, const TemplateFeatures& features);
  // The extraction add_template(tpl) runs (deterministic with OpenCV on one thread).
  TemplateFeatures extract_template_features(const PlanarTemplate& tpl);
  // The configuration fields the extraction depends on, as text (not the seed, which only the
  // index uses): equal keys and equal images give equal features.
  std::string template_extraction_key() const;
  int template_count() const { return static_cast<int>(templates_.size()); }
  const PlanarTemplate& template_at(int i) const {
    return *templates_[static_cast<std::size_t>(i)]->tpl;
  }
  const DetectorConfig& config() const { return config_; }

  // The best passing detection over all templates (or `only` when ≥ 0).
  Detection detect(const FrameView& frame, int only = -1);

  // One detection attempt inside `region` of the image (clipped to it), with features found on
  // that region resized by `scale` (0 < scale ≤ 1), and no full-resolution retry: the bounded
  // search of the tracker (the predicted region after a loss, or one tile of a sliced full-
  // resolution scan). Its cost grows with region area × scale², so a small region can be
  // searched at full resolution for the price of a ½-scale full frame. Image coordinates stay
  // those of the whole frame. `max_features` > 0 caps the scene features (the strongest kept;
  // SIFT's descriptors and the matching cost grow with them, so this bounds a cluttered frame).
  Detection detect_region(const FrameView& frame, const cv::Rect& region, double scale,
                          int only = -1, int max_features = -1);

  // Pixels the last detect() or detect_region() ran SIFT on: the searched region's area × its
  // scale², summed over the retries. A detection's cost follows it, so the tracker's sliced
  // search is checked against it (tests), without a clock.
  double last_searched_px() const { return searched_px_; }

  // The grey full-resolution image of the last detect() (the tracker reuses it).
  const cv::Mat& grey() const { return grey_; }
  HomographyRefiner& refiner(int i) { return templates_[static_cast<std::size_t>(i)]->refiner; }

  // Pixels near the quadrilateral of `h` that the depth puts in front of the plane of `pose`
  // (measured with the depth's `depth_scale`) by more than occlusion_margin·Z, grown by half an
  // LK window: a finger or a jaw over the cover. Empty when there is no depth or nothing is in
  // front. The buffer is a member, reused frame to frame.
  const cv::Mat& occlusion_mask(const FrameView& frame, int template_index, const cv::Matx33d& h,
                                const ObjectPose& pose, double depth_scale);

  // Pose, inliers and confidence for a homography already refined on `grey` (also the tracker's).
  void finish(const FrameView& frame, int template_index, const cv::Matx33d& h,
              const std::vector<cv::Point2f>& template_points,
              const std::vector<cv::Point2f>& image_points, Detection& d);

 private:
  struct TemplateEntry {
    TemplateEntry(const PlanarTemplate& t, const DetectorConfig& c)
        : tpl(std::make_unique<PlanarTemplate>(t)), refiner(*tpl, c) {}
    std::unique_ptr<PlanarTemplate> tpl;
    std::vector<cv::KeyPoint> keypoints;
    int first_row = 0;  // of this template's descriptors in the shared index
    HomographyRefiner refiner;
  };

  Detection detect_at(const FrameView& frame, int only, double scale, const cv::Rect& region,
                      int max_features = -1);
  Detection detect_one(const FrameView& frame, int index, double scale);
  void make_grey(const cv::Mat& image);

  DetectorConfig config_;
  FeatureExtractor extractor_;
  std::vector<std::unique_ptr<TemplateEntry>> templates_;
  // One search index over every template's descriptors: a scene descriptor is looked up once,
  // not once per template, and the ratio test also rejects features two templates share.
  cv::Mat all_descriptors_;
  std::vector<int> row_template_;
  std::unique_ptr<TemplateMatcher> matcher_;
  std::vector<FeatureMatch> all_matches_;
  SeededRng rng_;
  cv::Mat grey_;
  cv::Mat small_;
  double searched_px_ = 0.0;
  cv::Point2f region_origin_{0.0F, 0.0F};  // of the region the scene keypoints were found in
  std::vector<cv::KeyPoint> scene_keypoints_;
  cv::Mat scene_descriptors_;
  std::vector<FeatureMatch> matches_;
  std::vector<cv::Point2f> src_;
  std::vector<cv::Point2f> dst_;
  std::vector<unsigned char> mask_;
  cv::Mat occluded_;
  cv::Mat occluded_grown_;
  cv::Mat no_mask_;
};

}  // namespace labmm::core::vision
