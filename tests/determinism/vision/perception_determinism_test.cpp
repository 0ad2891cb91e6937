// Two fresh detector + tracker pipelines over the same seeded render sequence must publish
// bit-identical results (FLANN reseeded, USAC seeded, the plane RANSAC reseeded per frame).
#include <gtest/gtest.h>

#include <opencv2/core/utility.hpp>

#include "labmm/test/test_options.hpp"
#include "sequence_digest.hpp"

namespace v = labmm::core::vision;

namespace {

std::uint64_t run_once(const v::BenchmarkAssets& assets, std::uint64_t seed) {
  v::PlanarDetector detector;
  v::add_benchmark_templates(assets, detector);
  return labmm::test::digest_sequence(assets, detector, seed).hash;
}

}  // namespace

TEST(PerceptionDeterminism, SameSeedSameHash) {
  cv::setNumThreads(1);
  const v::BenchmarkAssets assets = v::load_benchmark_assets();
  ASSERT_TRUE(assets.ok()) << assets.missing;
  const std::uint64_t a = run_once(assets, labmm::test::seed());
  const std::uint64_t b = run_once(assets, labmm::test::seed());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, run_once(assets, labmm::test::seed() + 1));
}
