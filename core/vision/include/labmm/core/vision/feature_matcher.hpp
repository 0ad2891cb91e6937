#pragma once
// Features and matching for one template: the template's keypoints, descriptors and search index
// (built once), and the scene → template matching with the ratio test and the match filter.
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "labmm/core/vision/detector_config.hpp"

namespace labmm::core::vision {

// Keypoints and descriptors of one image with the configured detector.
class FeatureExtractor {
 public:
  explicit FeatureExtractor(const DetectorConfig& config);
  void extract(const cv::Mat& grey, int max_features, std::vector<cv::KeyPoint>& keypoints,
               cv::Mat& descriptors);
  bool binary() const { return config_.feature != FeatureType::kSift; }

 private:
  DetectorConfig config_;
  cv::Ptr<cv::Feature2D> feature_;
  int cached_budget_ = 0;
};

struct FeatureMatch {
  int template_index;  // into the template keypoints
  int scene_index;     // into the scene keypoints
  float distance;
};

class TemplateMatcher {
 public:
  TemplateMatcher(const DetectorConfig& config, const cv::Mat& template_descriptors);

  // Ratio test, then the configured filter; `out` is cleared first.
  void match(const cv::Mat& scene_descriptors, std::vector<FeatureMatch>& out);

 private:
  DetectorConfig config_;
  cv::Mat template_descriptors_;
  cv::Ptr<cv::DescriptorMatcher> matcher_;
  std::vector<std::vector<cv::DMatch>> knn_;
  std::vector<int> best_for_template_;
};

}  // namespace labmm::core::vision
