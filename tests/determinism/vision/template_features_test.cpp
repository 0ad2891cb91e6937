// PlanarDetector::add_template(tpl, features) with features extracted elsewhere (another
// detector, another seed, the global RNG disturbed in between: what a cache hands over) gives
// bit-identical detections and tracks to add_template(tpl), which extracts them itself.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core/utility.hpp>

#include "labmm/test/test_options.hpp"
#include "sequence_digest.hpp"

namespace v = labmm::core::vision;

namespace {

labmm::test::SequenceDigest run_once(const v::BenchmarkAssets& assets, std::uint64_t seed,
                                     bool given_features) {
  v::DetectorConfig config;
  config.seed = seed;
  v::PlanarDetector detector(config);
  for (std::size_t i = 0; i < assets.objects.size(); ++i) {
    const v::SceneObject& o = assets.objects[i];
    const v::PlanarTemplate tpl(assets.object_names[i], o.texture, o.width_m, o.height_m);
    if (given_features) {
      v::DetectorConfig other = config;
      other.seed = seed + 99;  // the seed is not part of the extraction
      v::PlanarDetector extractor(other);
      EXPECT_EQ(extractor.template_extraction_key(), detector.template_extraction_key());
      const v::TemplateFeatures f = extractor.extract_template_features(tpl);
      for (int k = 0; k < 7; ++k) cv::theRNG().next();
      detector.add_template(tpl, f);
    } else {
      detector.add_template(tpl);
    }
  }
  return labmm::test::digest_sequence(assets, detector, seed);
}

}  // namespace

TEST(TemplateFeatures, GivenFeaturesGiveTheSameDetectionsAsExtractingThem) {
  cv::setNumThreads(1);
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << assets.missing;
  for (std::uint64_t c = 0; c < static_cast<std::uint64_t>(labmm::test::case_count(2)); ++c) {
    const std::uint64_t seed = labmm::test::seed() + c;
    const labmm::test::SequenceDigest own = run_once(assets, seed, false);
    const labmm::test::SequenceDigest given = run_once(assets, seed, true);
    EXPECT_GT(own.detected, 0) << "seed " << seed;  // the comparison covers detections
    EXPECT_EQ(own.detected, given.detected) << "seed " << seed;
    EXPECT_EQ(own.hash, given.hash) << "seed " << seed;
  }
}

TEST(TemplateFeatures, ExtractionKeyNamesEveryExtractionSetting) {
  const v::DetectorConfig base;
  const std::string key = v::PlanarDetector(base).template_extraction_key();
  v::DetectorConfig c = base;
  c.seed = 1234;
  c.flann_checks = 64;  // matching, not extraction
  EXPECT_EQ(v::PlanarDetector(c).template_extraction_key(), key);
  c = base;
  c.sift_contrast_threshold = std::nextafter(base.sift_contrast_threshold, 1.0);
  EXPECT_NE(v::PlanarDetector(c).template_extraction_key(), key);
  c = base;
  c.sift_octave_layers = 4;
  EXPECT_NE(v::PlanarDetector(c).template_extraction_key(), key);
  c = base;
  c.max_template_features = 500;
  EXPECT_NE(v::PlanarDetector(c).template_extraction_key(), key);
  c = base;
  c.feature = v::FeatureType::kOrb;
  EXPECT_NE(v::PlanarDetector(c).template_extraction_key(), key);
}
