// Detection on real photos from Debian's opencv-doc: the box of OpenCV's feature tutorial in its
// cluttered scene, the graffiti pair with its published ground-truth homography, negatives on
// other photos and on a mirror image, and every feature/matcher/estimator combination.
#include <gtest/gtest.h>

#include <cstdlib>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "labmm/core/vision/image_files.hpp"
#include "labmm/core/vision/planar_detector.hpp"

namespace v = labmm::core::vision;

namespace {

cv::Mat doc(const char* name, int flags = cv::IMREAD_COLOR) {
  cv::Mat m = v::load_opencv_doc_image(name, flags);
  if (m.empty()) {
    ADD_FAILURE() << "opencv-doc image missing: " << name << " (install opencv-doc)";
  }
  return m;
}

v::Detection detect(const v::DetectorConfig& c, const cv::Mat& tpl, const cv::Mat& scene,
                    double w_m = 0.2) {
  v::PlanarDetector d(c);
  d.add_template(v::PlanarTemplate("t", tpl, w_m, w_m * tpl.rows / tpl.cols));
  v::FrameView f;
  f.image = scene;
  f.camera.width_px = scene.cols;
  f.camera.height_px = scene.rows;
  return d.detect(f);
}

v::DetectorConfig full_resolution() {
  v::DetectorConfig c;
  c.detect_scale = 1.0;
  c.max_scene_features = 0;
  return c;
}

// The box's corners in box_in_scene.png, read off the image (±4 px).
const std::array<cv::Point2d, 4> kBoxCorners = {
    cv::Point2d{117, 160}, {284, 175}, {267, 297}, {89, 272}};

}  // namespace

TEST(RealPhotos, FindsTheBoxInItsClutteredScene) {
  const v::Detection d = detect(full_resolution(), doc("box.png"), doc("box_in_scene.png"));
  ASSERT_TRUE(d.detected) << v::to_string(d.gate);
  EXPECT_GE(d.inliers, 40);
  EXPECT_GT(d.confidence, 0.5);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT(cv::norm(d.corners[i] - kBoxCorners[i]), 4.0) << "corner " << i;
  }
}

TEST(RealPhotos, GraffitiHomographyMatchesTheGroundTruth) {
  // Mikolajczyk's graffiti pair: H1to3p is the published image 1 → image 3 homography.
  cv::FileStorage fs(std::string(v::kOpenCvDocData) + "/H1to3p.xml", cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat gt;
  fs.getFirstTopLevelNode() >> gt;
  ASSERT_EQ(gt.rows, 3);
  const cv::Matx33d h_gt(gt);
  const cv::Mat g1 = doc("graf1.png");
  const v::Detection d = detect(full_resolution(), g1, doc("graf3.png"), 0.24);
  ASSERT_TRUE(d.detected) << v::to_string(d.gate);
  // Compare on an interior grid (the ground truth is only defined where the walls overlap).
  double worst = 0.0;
  for (int y = 160; y <= 480; y += 80) {
    for (int x = 200; x <= 600; x += 100) {
      const cv::Vec3d a = d.h * cv::Vec3d(x, y, 1);
      const cv::Vec3d b = h_gt * cv::Vec3d(x, y, 1);
      worst = std::max(worst, cv::norm(cv::Point2d(a[0] / a[2], a[1] / a[2]) -
                                       cv::Point2d(b[0] / b[2], b[1] / b[2])));
    }
  }
  EXPECT_LT(worst, 2.0);
}

TEST(RealPhotos, AbsentObjectsAreNeverDetected) {
  const cv::Mat box = doc("box.png");
  for (const char* scene : {"graf1.png", "home.jpg", "fruits.jpg", "building.jpg", "baboon.jpg",
                            "messi5.jpg", "left01.jpg", "board.jpg", "stuff.jpg", "smarties.png"}) {
    const v::Detection d = detect(full_resolution(), box, doc(scene));
    EXPECT_FALSE(d.detected) << "box found in " << scene;
  }
  // A cover whose scene holds only its mirror image is absent too.
  cv::Mat mirrored;
  cv::flip(doc("box_in_scene.png"), mirrored, 1);
  EXPECT_FALSE(detect(full_resolution(), box, mirrored).detected);
}

TEST(RealPhotos, EveryFeatureAndMatcherFindsTheBox) {
  struct Combo {
    v::FeatureType f;
    v::MatcherType m;
    v::MatchFilter filter;
    v::HomographyMethod h;
  };
  const Combo combos[] = {
      {v::FeatureType::kSift, v::MatcherType::kFlannKdTree, v::MatchFilter::kUnique,
       v::HomographyMethod::kUsac},
      {v::FeatureType::kSift, v::MatcherType::kBruteForce, v::MatchFilter::kCrossCheck,
       v::HomographyMethod::kRansac},
      {v::FeatureType::kSift, v::MatcherType::kFlannKdTree, v::MatchFilter::kNone,
       v::HomographyMethod::kRansac},
      {v::FeatureType::kOrb, v::MatcherType::kBruteForce, v::MatchFilter::kCrossCheck,
       v::HomographyMethod::kUsac},
      {v::FeatureType::kAkaze, v::MatcherType::kFlannLsh, v::MatchFilter::kUnique,
       v::HomographyMethod::kUsac},
      {v::FeatureType::kBrisk, v::MatcherType::kBruteForce, v::MatchFilter::kUnique,
       v::HomographyMethod::kRansac},
  };
  const cv::Mat box = doc("box.png");
  const cv::Mat scene = doc("box_in_scene.png");
  for (const Combo& c : combos) {
    v::DetectorConfig cfg = full_resolution();
    cfg.feature = c.f;
    cfg.matcher = c.m;
    cfg.filter = c.filter;
    cfg.homography = c.h;
    if (c.f == v::FeatureType::kOrb) {
      cfg.max_scene_features = 3000;
      cfg.max_template_features = 3000;
    }
    const v::Detection d = detect(cfg, box, scene);
    ASSERT_TRUE(d.detected) << "feature " << static_cast<int>(c.f) << " matcher "
                            << static_cast<int>(c.m) << ": " << v::to_string(d.gate) << " matches "
                            << d.matches;
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_LT(cv::norm(d.corners[i] - kBoxCorners[i]), 5.0);
    }
  }
  v::DetectorConfig bad = full_resolution();
  bad.matcher = v::MatcherType::kFlannLsh;  // LSH needs binary descriptors
  EXPECT_THROW(detect(bad, box, scene), std::invalid_argument);
}

TEST(RealPhotos, GzipCompressedImagesLoad) {
  // Debian may ship an example compressed; the loader reads *.gz transparently.
  const cv::Mat box = doc("box.png", cv::IMREAD_GRAYSCALE);
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", box, png));
  const std::string path = ::testing::TempDir() + "/labmm_box_test.png.gz";
  const std::string plain = ::testing::TempDir() + "/labmm_box_plain.png";
  ASSERT_TRUE(cv::imwrite(plain, box));
  ASSERT_EQ(std::system(("gzip -c " + plain + " > " + path).c_str()), 0);
  const cv::Mat back = v::load_image(path, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(cv::norm(back, box, cv::NORM_INF), 0.0);
  // And by the name without .gz when only the compressed file exists.
  const cv::Mat by_stem = v::load_image(path.substr(0, path.size() - 3), cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(by_stem.empty());
}
