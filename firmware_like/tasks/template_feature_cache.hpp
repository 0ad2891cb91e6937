#pragma once
// A process-wide cache of template features (SIFT keypoints and descriptors), keyed by the
// template image's content and the detector's extraction configuration. Extracting the
// features of the book's cover is about 0.4 s of a simulated trial's CPU, the same work in
// every trial: the campaign's fork server extracts them once in its parent and every forked
// trial inherits them. Only the features are shared; each detector still builds its own search
// index from them (that index depends on the trial's seed), so a trial's result is the same
// whether the cache was warm or cold (tests/determinism/campaign).
//
// Thread-safe (a mutex). Entries are never evicted: a process sees a handful of templates.
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/planar_detector.hpp"
#include "labmm/core/vision/planar_template.hpp"

namespace labmm::firmware {

class TemplateFeatureCache {
 public:
  // The one instance of the process (inherited by fork()).
  static TemplateFeatureCache& process();

  // The features `detector` would extract from `tpl`: a copy of the cached ones when the same
  // extraction key and the same grey pixels (compared byte for byte, not just by hash) were
  // seen before, else extracted now and kept.
  core::vision::TemplateFeatures features(const core::vision::PlanarTemplate& tpl,
                                          core::vision::PlanarDetector& detector);

  std::size_t hits() const;
  std::size_t misses() const;
  std::size_t size() const;
  void clear();  // and the counters (tests compare cold and warm runs)

 private:
  struct Entry {
    std::string key;
    std::uint64_t content_hash = 0;
    cv::Mat grey;  // the image itself, so that a hash collision cannot return wrong features
    core::vision::TemplateFeatures features;
  };

  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
  std::size_t hits_ = 0;
  std::size_t misses_ = 0;
};

// The detector configuration of the perception task (PerceptionTask::init), in one place so
// that warming the cache and the task agree on the extraction key.
core::vision::DetectorConfig perception_detector_config(std::uint64_t seed);

// Extracts the features the perception task will need for this template into the process's
// cache (OpenCV set to one thread first, as the task does: SIFT's keypoint order is only
// reproducible on one thread). A fork server calls it before forking its trials.
void warm_perception_template_features(const cv::Mat& image, double width_m, double height_m);

// FNV-1a (core/runtime's hasher) over the image's size, type and pixels (row by row: a ROI's
// padding is not content).
std::uint64_t image_content_hash(const cv::Mat& image);

}  // namespace labmm::firmware
