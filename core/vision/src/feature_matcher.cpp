#include "labmm/core/vision/feature_matcher.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/flann.hpp>

namespace labmm::core::vision {

namespace {

cv::Ptr<cv::Feature2D> make_feature(const DetectorConfig& c, int max_features) {
  switch (c.feature) {
    case FeatureType::kSift:
      return cv::SIFT::create(max_features, c.sift_octave_layers, c.sift_contrast_threshold);
    case FeatureType::kOrb:
      return cv::ORB::create(max_features > 0 ? max_features : 2000, 1.2F, 8, 15, 0, 2,
                             cv::ORB::HARRIS_SCORE, 15);
    case FeatureType::kAkaze:
      return cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, 0.0008F);
    case FeatureType::kBrisk:
      return cv::BRISK::create(20);
  }
  throw std::invalid_argument("unknown feature type");
}

}  // namespace

FeatureExtractor::FeatureExtractor(const DetectorConfig& config)
    : config_(config), feature_(make_feature(config, 0)) {}

void FeatureExtractor::extract(const cv::Mat& grey, int max_features,
                               std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) {
  keypoints.clear();
  if (config_.feature == FeatureType::kSift || config_.feature == FeatureType::kOrb) {
    // These two keep the strongest responses themselves when given a budget.
    if (max_features > 0 && max_features != cached_budget_) {
      feature_ = make_feature(config_, max_features);
      cached_budget_ = max_features;
    }
    feature_->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
    return;
  }
  feature_->detect(grey, keypoints);
  if (max_features > 0) {
    cv::KeyPointsFilter::retainBest(keypoints, max_features);
  }
  feature_->compute(grey, keypoints, descriptors);
}

TemplateMatcher::TemplateMatcher(const DetectorConfig& config, const cv::Mat& template_descriptors)
    : config_(config), template_descriptors_(template_descriptors) {
  const bool binary = config.feature != FeatureType::kSift;
  switch (config.matcher) {
    case MatcherType::kFlannKdTree:
      if (binary) {
        throw std::invalid_argument("FLANN kd-tree needs float descriptors (SIFT); use LSH");
      }
      matcher_ = cv::makePtr<cv::FlannBasedMatcher>(
          cv::makePtr<cv::flann::KDTreeIndexParams>(config.flann_trees),
          cv::makePtr<cv::flann::SearchParams>(config.flann_checks));
      break;
    case MatcherType::kFlannLsh:
      if (!binary) {
        throw std::invalid_argument("FLANN LSH needs binary descriptors (ORB, AKAZE, BRISK)");
      }
      matcher_ = cv::makePtr<cv::FlannBasedMatcher>(
          cv::makePtr<cv::flann::LshIndexParams>(6, 12, 1),
          cv::makePtr<cv::flann::SearchParams>(config.flann_checks));
      break;
    case MatcherType::kBruteForce:
      matcher_ = cv::makePtr<cv::BFMatcher>(binary ? cv::NORM_HAMMING : cv::NORM_L2, false);
      break;
  }
  if (!template_descriptors_.empty()) {
    // FLANN draws its random trees from cv::theRNG(): reseed, so an index is the same each run.
    cv::theRNG().state = config.seed * 0x9E3779B97F4A7C15ULL + 1;
    matcher_->add(std::vector<cv::Mat>{template_descriptors_});
    matcher_->train();
  }
}

void TemplateMatcher::match(const cv::Mat& scene_descriptors, std::vector<FeatureMatch>& out) {
  out.clear();
  if (scene_descriptors.empty() || template_descriptors_.rows < 2) {
    return;
  }
  knn_.clear();
  matcher_->knnMatch(scene_descriptors, knn_, 2);
  const auto ratio = static_cast<float>(config_.ratio);
  for (const auto& k : knn_) {
    if (k.empty()) {
      continue;
    }
    if (k.size() >= 2 && !(k[0].distance < ratio * k[1].distance)) {
      continue;
    }
    if (k.size() < 2 && config_.feature == FeatureType::kSift) {
      continue;
    }
    out.push_back({k[0].trainIdx, k[0].queryIdx, k[0].distance});
  }
  if (config_.filter == MatchFilter::kNone) {
    return;
  }
  // One match per template point: the closest. (Each scene point already has one.) Many scene
  // points voting for one template point are a repeated texture or noise, and they pull RANSAC
  // toward a degenerate model.
  best_for_template_.assign(static_cast<std::size_t>(template_descriptors_.rows), -1);
  for (std::size_t i = 0; i < out.size(); ++i) {
    int& b = best_for_template_[static_cast<std::size_t>(out[i].template_index)];
    if (b < 0 || out[i].distance < out[static_cast<std::size_t>(b)].distance) {
      b = static_cast<int>(i);
    }
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (best_for_template_[static_cast<std::size_t>(out[i].template_index)] !=
        static_cast<int>(i)) {
      continue;
    }
    if (config_.filter == MatchFilter::kCrossCheck) {
      // The template point's nearest scene descriptor must be this scene point.
      const cv::Mat t = template_descriptors_.row(out[i].template_index);
      const int norm = config_.feature == FeatureType::kSift ? cv::NORM_L2 : cv::NORM_HAMMING;
      bool is_nearest = true;
      for (int s = 0; s < scene_descriptors.rows && is_nearest; ++s) {
        if (s != out[i].scene_index &&
            cv::norm(t, scene_descriptors.row(s), norm) < static_cast<double>(out[i].distance)) {
          is_nearest = false;
        }
      }
      if (!is_nearest) {
        continue;
      }
    }
    out[n++] = out[i];
  }
  out.resize(n);
}

}  // namespace labmm::core::vision
