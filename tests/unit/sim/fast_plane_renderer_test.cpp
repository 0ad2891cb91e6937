// The wrist camera's FastPlaneRenderer against core/vision's RgbdRenderer (supersample 1) on the
// cell's own scene with the sensor noise off: the same exact depths, the same ids but for a few
// edge pixels, nearly the same colours; from the default view and from seeded random views.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/drivers/sim/world/cell_geometry.hpp"
#include "labmm/drivers/sim/world/scenario.hpp"
#include "labmm/drivers/sim/world/wrist_camera.hpp"
#include "labmm/test/test_options.hpp"
#include "look_at.hpp"
#include "sim_test_views.hpp"

namespace sw = labmm::drivers::sim::world;
namespace v = labmm::core::vision;

namespace {

using labmm::test::sim::look_at;

sw::Scenario noiseless() {
  sw::Scenario s;
  s.camera.read_noise_dn = 0.0;
  s.camera.shot_noise_gain = 0.0;
  s.camera.depth_noise = false;
  s.camera.depth_dropout = 0.0;
  return s;
}

struct Diff {
  double max_depth_mm = 0.0;   // over pixels both measured
  double id_mismatch = 0.0;    // fraction of pixels
  double colour_mad_dn = 0.0;  // mean |Δ| over all channels
  double depth_valid_mismatch = 0.0;
};

Diff compare(const v::RenderedFrame& fast, const v::RenderedFrame& ref) {
  Diff d;
  std::int64_t ids = 0;
  std::int64_t valid = 0;
  double sum = 0.0;
  const int n = fast.id.rows * fast.id.cols;
  for (int y = 0; y < fast.id.rows; ++y) {
    for (int x = 0; x < fast.id.cols; ++x) {
      const auto a = fast.depth_mm.at<std::uint16_t>(y, x);
      const auto b = ref.depth_mm.at<std::uint16_t>(y, x);
      const bool same_id = fast.id.at<std::uint16_t>(y, x) == ref.id.at<std::uint16_t>(y, x);
      ids += same_id ? 0 : 1;
      valid += (a == 0) != (b == 0) ? 1 : 0;
      if (same_id) {
        // Exact depths of the same surface (the true depths, before the mm quantisation).
        d.max_depth_mm = std::max(
            d.max_depth_mm, 1e3 * std::abs(static_cast<double>(fast.depth_true_m.at<float>(y, x)) -
                                           static_cast<double>(ref.depth_true_m.at<float>(y, x))));
      }
      for (int k = 0; k < 3; ++k) {
        sum += std::abs(static_cast<int>(fast.colour.at<cv::Vec3b>(y, x)[k]) -
                        static_cast<int>(ref.colour.at<cv::Vec3b>(y, x)[k]));
      }
    }
  }
  d.id_mismatch = static_cast<double>(ids) / n;
  d.depth_valid_mismatch = static_cast<double>(valid) / n;
  d.colour_mad_dn = sum / (3.0 * n);
  return d;
}

sw::WristCamera::Pose default_pose(const sw::Scenario& s) {
  sw::WristCamera::Pose p;
  p.world_T_object = labmm::test::sim::resting_cover_pose(s);
  const Eigen::Vector3d target = p.world_T_object.translation();
  p.world_T_camera = look_at(target + Eigen::Vector3d(-0.15, 0.02, 0.40), target, 0.0);
  // The TCP 8 cm ahead of the camera, pointing the same way (the fingers in view).
  p.world_T_tcp = p.world_T_camera;
  p.world_T_tcp.translation() += p.world_T_camera.linear() * Eigen::Vector3d(0.0, 0.03, 0.12);
  p.finger_opening_m = 0.05;
  p.t_s = 0.0;
  return p;
}

void expect_close(sw::WristCamera& cam, const char* what) {
  v::RgbdRenderer reference;
  v::RenderedFrame ref;
  reference.render(cam.source().view(), ref);
  const Diff d = compare(cam.source().render_latest(), ref);
  std::printf("%s: depth %.4f mm, ids %.4f, valid %.4f, colour %.2f DN\n", what, d.max_depth_mm,
              d.id_mismatch, d.depth_valid_mismatch, d.colour_mad_dn);
  EXPECT_LE(d.max_depth_mm, 0.5) << what;
  EXPECT_LE(d.id_mismatch, 0.01) << what;
  EXPECT_LE(d.depth_valid_mismatch, 0.01) << what;
  EXPECT_LE(d.colour_mad_dn, 3.0) << what;
}

}  // namespace

TEST(FastPlaneRenderer, MatchesTheReferenceRendererFromTheDefaultView) {
  const sw::Scenario s = noiseless();
  const sw::CellGeometry g(s);
  sw::WristCamera cam(s, g, 7);
  cam.capture(default_pose(s), 0);
  // The view sees the book, the table and the fingers (a test that looks at nothing proves
  // nothing).
  const cv::Mat& id = cam.source().render_latest().id;
  EXPECT_GT(cv::countNonZero(id == sw::WristCamera::kObjectId), 5000);
  EXPECT_GT(cv::countNonZero(id == 10), 5000);
  expect_close(cam, "default view");
}

TEST(FastPlaneRenderer, MatchesTheReferenceRendererFromRandomViews) {
  const sw::Scenario s = noiseless();
  const sw::CellGeometry g(s);
  sw::WristCamera cam(s, g, 7);
  std::mt19937_64 rng(labmm::test::seed());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::uint64_t cases = labmm::test::case_count(6);
  for (std::uint64_t i = 0; i < cases; ++i) {
    sw::WristCamera::Pose p = default_pose(s);
    p.world_T_object.translation() += Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.0);
    p.world_T_object.linear() =
        Eigen::AngleAxisd(s.object.yaw_rad + 0.5 * u(rng), Eigen::Vector3d::UnitZ())
            .toRotationMatrix() *
        Eigen::AngleAxisd(0.3 * u(rng), Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d target =
        p.world_T_object.translation() + Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.0);
    const Eigen::Vector3d eye =
        target + Eigen::Vector3d(0.3 * u(rng) - 0.1, 0.3 * u(rng), 0.35 + 0.3 * (u(rng) + 1.0));
    p.world_T_camera = look_at(eye, target, 0.4 * u(rng));
    p.world_T_tcp = p.world_T_camera;
    p.world_T_tcp.translation() += p.world_T_camera.linear() * Eigen::Vector3d(0.0, 0.03, 0.12);
    p.finger_opening_m = 0.02 + 0.03 * (u(rng) + 1.0);
    p.t_s = 0.0;
    cam.capture(p, static_cast<std::int64_t>(i));
    // Each view sees the book (a view of only the table would compare the easy part).
    EXPECT_GT(cv::countNonZero(cam.source().render_latest().id == sw::WristCamera::kObjectId), 1000)
        << "case " << i;
    expect_close(cam, ("case " + std::to_string(i)).c_str());
  }
}

TEST(FastPlaneRenderer, TheVectorAndThePlainBlendGiveTheSameBytes) {
  const sw::Scenario s = noiseless();
  const sw::CellGeometry g(s);
  sw::WristCamera cam(s, g, 7);
  std::mt19937_64 rng(labmm::test::seed());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::uint64_t cases = labmm::test::case_count(4);
  sw::FastPlaneRenderer vector;
  sw::FastPlaneRenderer plain;
  plain.set_vector_blend(false);
  for (std::uint64_t i = 0; i < cases; ++i) {
    sw::WristCamera::Pose p = default_pose(s);
    const Eigen::Vector3d target = p.world_T_object.translation();
    // From close (the cover magnified) to far (minified: the pre-shrunk levels).
    const Eigen::Vector3d eye =
        target + Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 0.15 + 0.5 * (u(rng) + 1.0));
    p.world_T_camera = look_at(eye, target, 0.5 * u(rng));
    p.world_T_tcp = p.world_T_camera;
    p.world_T_tcp.translation() += p.world_T_camera.linear() * Eigen::Vector3d(0.0, 0.03, 0.12);
    cam.capture(p, static_cast<std::int64_t>(i));
    v::RenderedFrame a;
    v::RenderedFrame b;
    vector.render(cam.source().view(), a);
    plain.render(cam.source().view(), b);
    EXPECT_GT(cv::countNonZero(a.id == sw::WristCamera::kObjectId), 1000) << "case " << i;
    EXPECT_EQ(cv::norm(a.colour, b.colour, cv::NORM_INF), 0.0) << "case " << i;
    EXPECT_EQ(cv::norm(a.id, b.id, cv::NORM_INF), 0.0) << "case " << i;
    // The z-test's paths too: the same 1/Z, so the same depths.
    EXPECT_EQ(cv::norm(a.depth_true_m, b.depth_true_m, cv::NORM_INF), 0.0) << "case " << i;
    EXPECT_EQ(cv::norm(a.depth_mm, b.depth_mm, cv::NORM_INF), 0.0) << "case " << i;
  }
}

// Gain, vignetting and bias inside the renderer (the default; the wrist camera leaves them to
// FastSensorNoise) give the bytes of the OpenCV chain the renderer used before: convertTo to
// float, multiply by a CV_32FC3 factor image, convertTo with the bias (rounded to nearest even,
// saturated). A gain, bias and vignetting that round, clip at 255 and clip at 0 somewhere.
TEST(FastPlaneRenderer, GainInTheRendererGivesTheOpenCvChainsBytes) {
  sw::Scenario s = noiseless();
  s.camera.gain = 1.37;
  s.camera.vignetting = 0.35;
  const sw::CellGeometry g(s);
  sw::WristCamera cam(s, g, 7);
  cam.capture(default_pose(s), 0);
  for (const double bias : {0.0, -17.25, 23.5}) {
    v::RenderScene view = cam.source().view();
    view.photometric.bias = bias;
    sw::FastPlaneRenderer inside;
    sw::FastPlaneRenderer post;
    post.set_gain_in_post_process(true);
    v::RenderedFrame a;
    v::RenderedFrame b;
    inside.render(view, a);
    post.render(view, b);
    const v::PhotometricModel& m = view.photometric;
    const int w = b.colour.cols;
    const int h = b.colour.rows;
    cv::Mat factor(h, w, CV_32FC3);
    const double cx = (w - 1) * 0.5;
    const double cy = (h - 1) * 0.5;
    const double r2max = cx * cx + cy * cy;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max;
        const auto f = static_cast<float>((1.0 - m.vignetting * r2) * m.gain);
        factor.at<cv::Vec3f>(y, x) = {f, f, f};
      }
    }
    cv::Mat scratch;
    b.colour.convertTo(scratch, CV_32FC3);
    cv::multiply(scratch, factor, scratch);
    cv::Mat expected;
    scratch.convertTo(expected, CV_8UC3, 1.0, m.bias);
    EXPECT_EQ(cv::norm(a.colour, expected, cv::NORM_INF), 0.0) << "bias " << bias;
    EXPECT_GT(cv::countNonZero(expected.reshape(1) == 255), 0) << "bias " << bias;
    if (bias < 0.0) {
      EXPECT_GT(cv::countNonZero(expected.reshape(1) == 0), 0) << "bias " << bias;
    }
  }
}
