#include "tasks/template_feature_cache.hpp"

#include <cstring>

#include <opencv2/core/utility.hpp>

#include "labmm/core/runtime/fnv1a_hasher.hpp"

namespace labmm::firmware {

namespace vision = core::vision;

namespace {

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.rows != b.rows || a.cols != b.cols || a.type() != b.type()) return false;
  const std::size_t row_bytes = static_cast<std::size_t>(a.cols) * a.elemSize();
  for (int r = 0; r < a.rows; ++r) {
    if (std::memcmp(a.ptr(r), b.ptr(r), row_bytes) != 0) return false;
  }
  return true;
}

vision::TemplateFeatures copy_of(const vision::TemplateFeatures& f) {
  return {f.keypoints, f.descriptors.clone()};
}

}  // namespace

vision::DetectorConfig perception_detector_config(std::uint64_t seed) {
  vision::DetectorConfig config;
  config.seed = seed;
  return config;
}

void warm_perception_template_features(const cv::Mat& image, double width_m, double height_m) {
  cv::setNumThreads(1);
  const vision::PlanarTemplate tpl("object", image, width_m, height_m);
  vision::PlanarDetector detector(perception_detector_config(1));
  TemplateFeatureCache::process().features(tpl, detector);
}

std::uint64_t image_content_hash(const cv::Mat& image) {
  core::runtime::Fnv1aHasher h;
  for (const int v : {image.rows, image.cols, image.type()}) h.add(static_cast<std::uint64_t>(v));
  const std::size_t row_bytes = static_cast<std::size_t>(image.cols) * image.elemSize();
  for (int r = 0; r < image.rows; ++r) h.add_bytes(image.ptr(r), row_bytes);
  return h.value();
}

TemplateFeatureCache& TemplateFeatureCache::process() {
  static TemplateFeatureCache cache;
  return cache;
}

vision::TemplateFeatures TemplateFeatureCache::features(const vision::PlanarTemplate& tpl,
                                                        vision::PlanarDetector& detector) {
  const std::string key = detector.template_extraction_key();
  const std::uint64_t hash = image_content_hash(tpl.grey());
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Entry& e : entries_) {
    if (e.content_hash == hash && e.key == key && same_pixels(e.grey, tpl.grey())) {
      ++hits_;
      return copy_of(e.features);
    }
  }
  // Extracted under the lock: two threads asking for one template at once extract it once.
  Entry e;
  e.key = key;
  e.content_hash = hash;
  e.grey = tpl.grey().clone();
  e.features = detector.extract_template_features(tpl);
  ++misses_;
  entries_.push_back(std::move(e));
  return copy_of(entries_.back().features);
}

std::size_t TemplateFeatureCache::hits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hits_;
}

std::size_t TemplateFeatureCache::misses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return misses_;
}

std::size_t TemplateFeatureCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

void TemplateFeatureCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
  hits_ = 0;
  misses_ = 0;
}

}  // namespace labmm::firmware
