// The process-wide template-feature cache: a hit hands back exactly what an extraction gives,
// only for the same pixels and the same extraction settings; and a simulated trial has the same
// result (run hash and every other figure but wall time) with a cold cache, a cache warmed by
// an earlier trial, and a cache warmed by warm_sim_trial (the fork server's parent) — which
// must then be a hit, or the fork server would save nothing.
#include <gtest/gtest.h>

#include <cstring>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "labmm/core/vision/image_files.hpp"
#include "mission/sim_trial.hpp"
#include "tasks/template_feature_cache.hpp"

namespace fw = labmm::firmware;
namespace ms = labmm::firmware::mission;
namespace v = labmm::core::vision;

namespace {

void expect_same_features(const v::TemplateFeatures& a, const v::TemplateFeatures& b) {
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  ASSERT_GT(a.keypoints.size(), 100u);
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    const cv::KeyPoint& p = a.keypoints[i];
    const cv::KeyPoint& q = b.keypoints[i];
    ASSERT_TRUE(p.pt == q.pt && p.size == q.size && p.angle == q.angle &&
                p.response == q.response && p.octave == q.octave)
        << "keypoint " << i;
  }
  ASSERT_EQ(a.descriptors.size(), b.descriptors.size());
  ASSERT_EQ(a.descriptors.type(), b.descriptors.type());
  ASSERT_TRUE(a.descriptors.isContinuous() && b.descriptors.isContinuous());
  EXPECT_EQ(std::memcmp(a.descriptors.data, b.descriptors.data,
                        a.descriptors.total() * a.descriptors.elemSize()),
            0);
}

nlohmann::json trial(std::uint64_t seed) {
  ms::SimTrialOptions o;
  o.seed = seed;
  o.seed_given = true;
  o.randomize = true;
  o.duration_s = 4.0;
  bool bad = false;
  nlohmann::json j = ms::run_sim_trial(o, bad, nullptr);
  j.erase("wall_time_s");
  j["perception"].erase("latency_ms");
  return j;
}

}  // namespace

TEST(TemplateFeatureCache, HitsOnlyForTheSamePixelsAndSettings) {
  cv::setNumThreads(1);
  const cv::Mat image = v::load_opencv_doc_image("graf1.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  const v::PlanarTemplate tpl("t", image, 0.2, 0.16);
  fw::TemplateFeatureCache& cache = fw::TemplateFeatureCache::process();
  cache.clear();
  v::PlanarDetector detector(fw::perception_detector_config(1));
  const v::TemplateFeatures fresh =
      v::PlanarDetector(v::DetectorConfig{}).extract_template_features(tpl);

  v::TemplateFeatures first = cache.features(tpl, detector);
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_EQ(cache.hits(), 0u);
  expect_same_features(first, fresh);
  first.descriptors.setTo(0.0);  // a caller's copy: changing it does not change the cache
  const v::TemplateFeatures second = cache.features(tpl, detector);
  EXPECT_EQ(cache.hits(), 1u);
  expect_same_features(second, fresh);

  // The same pixels under another name and metric size: the same features.
  cache.features(v::PlanarTemplate("u", image, 0.3, 0.24), detector);
  EXPECT_EQ(cache.hits(), 2u);
  // One pixel changed: another image.
  cv::Mat changed = image.clone();
  cv::Vec3b& px = changed.at<cv::Vec3b>(100, 100);
  px[0] = static_cast<unsigned char>(255 - px[0]);
  cache.features(v::PlanarTemplate("t", changed, 0.2, 0.16), detector);
  EXPECT_EQ(cache.misses(), 2u);
  // Another extraction setting: another entry.
  v::DetectorConfig other = fw::perception_detector_config(1);
  other.sift_contrast_threshold *= 1.5;
  v::PlanarDetector other_detector(other);
  cache.features(tpl, other_detector);
  EXPECT_EQ(cache.misses(), 3u);
  EXPECT_EQ(cache.size(), 3u);
  // The seed is not an extraction setting.
  v::PlanarDetector seeded(fw::perception_detector_config(77));
  cache.features(tpl, seeded);
  EXPECT_EQ(cache.hits(), 3u);
  cache.clear();
}

TEST(TemplateFeatureCache, ColdAndWarmTrialsHaveTheSameResult) {
  fw::TemplateFeatureCache& cache = fw::TemplateFeatureCache::process();
  const std::uint64_t seed = 0x5EED'0000'0000'0003ULL;
  cache.clear();
  const nlohmann::json cold = trial(seed);
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_EQ(cache.hits(), 0u);
  ASSERT_GT(cold["perception"]["frames"].get<std::uint64_t>(), 0u);

  const nlohmann::json warm = trial(seed);
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(warm["hash"], cold["hash"]);
  EXPECT_EQ(warm, cold);

  // The fork server's warm-up (another trial's seed: the template does not depend on it).
  cache.clear();
  ms::SimTrialOptions o;
  o.seed = seed + 1;
  o.seed_given = true;
  o.randomize = true;
  ms::warm_sim_trial(o);
  EXPECT_EQ(cache.misses(), 1u);
  const nlohmann::json prewarmed = trial(seed);
  EXPECT_EQ(cache.hits(), 1u) << "the warm-up did not fill the entry the perception task reads";
  EXPECT_EQ(cache.misses(), 1u);
  EXPECT_EQ(prewarmed, cold);
}
