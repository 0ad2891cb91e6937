// Pose accuracy on seeded renders (cluttered photo backgrounds, sensor noise, the D435-like depth
// with its scale bias): (b) depth plane + alignment and (c) IPPE against the ground truth, and
// the source's 3-point method breaking when one of its points is occluded while (b) does not.
// `--cases N` sets the number of renders.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/planar_detector.hpp"
#include "labmm/core/vision/pose_estimators.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/core/vision/scene_sampler.hpp"
#include "labmm/test/test_options.hpp"

namespace v = labmm::core::vision;

namespace {

struct Fixture {
  v::BenchmarkAssets assets = v::load_benchmark_assets();
  v::CameraIntrinsics camera;
  v::RgbdRenderer renderer;
  v::RenderedFrame frame;
};

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x.empty() ? 1e9 : x[x.size() / 2];
}

}  // namespace

TEST(PoseAccuracy, DepthPlaneAndIppeOnSeededRenders) {
  Fixture fx;
  ASSERT_TRUE(fx.assets.ok()) << fx.assets.missing;
  v::SamplerConfig cfg;
  cfg.absent_fraction = 0.0;
  cfg.occlusion_probability = 0.0;
  const v::SceneSampler sampler(fx.camera, fx.assets.objects, fx.assets.backgrounds,
                                fx.assets.distractors, cfg);
  v::PlanarDetector det;
  v::add_benchmark_templates(fx.assets, det);
  v::SeededRng rng(labmm::test::seed());
  std::vector<double> b_mm;
  std::vector<double> b_deg;
  std::vector<double> c_mm;
  int detected = 0;
  const auto n = labmm::test::case_count(10);
  for (std::uint64_t k = 0; k < n; ++k) {
    const v::SampledScene sc = sampler.sample_frame(rng);
    ASSERT_TRUE(sc.truth.present);
    fx.renderer.render(sc.scene, fx.frame);
    const v::FrameView view{fx.frame.colour, fx.frame.depth_mm, 0.001, fx.camera};
    const v::Detection d = det.detect(view);
    if (!d.detected) {
      continue;
    }
    ++detected;
    ASSERT_EQ(d.template_index, sc.truth.object_index);
    ASSERT_TRUE(d.has_pose);
    EXPECT_EQ(d.pose_method, v::PoseMethod::kDepthPlane);
    const double e_mm = cv::norm(d.pose.t_m - sc.truth.t_m) * 1000.0;
    const double e_deg = v::rotation_error_deg(d.pose.r, sc.truth.r);
    EXPECT_LT(e_mm, 3.0) << "case " << k;
    EXPECT_LT(e_deg, 1.0) << "case " << k;
    b_mm.push_back(e_mm);
    b_deg.push_back(e_deg);
    // The depth scale bias (±1–2 %) is measured, not passed on to the pose.
    EXPECT_NEAR(d.depth_scale, 1.0 + sc.scene.depth.scale_bias, 0.004);
    v::PoseInput in;
    in.tpl = &det.template_at(d.template_index);
    in.camera = fx.camera;
    in.h = d.h;
    in.template_points = &d.template_points;
    in.image_points = &d.image_points;
    v::ObjectPose p;
    ASSERT_TRUE(v::estimate_pose_ippe(in, p));
    c_mm.push_back(cv::norm(p.t_m - sc.truth.t_m) * 1000.0);
    EXPECT_LT(v::rotation_error_deg(p.r, sc.truth.r), 3.0);
  }
  EXPECT_GE(detected, static_cast<int>(n) - 1);
  EXPECT_LT(median(b_mm), 1.0);
  EXPECT_LT(median(b_deg), 0.5);
  EXPECT_LT(median(c_mm), 5.0);
}

TEST(PoseAccuracy, ThreePointBreaksUnderAnOccludedPointDepthPlaneDoesNot) {
  Fixture fx;
  ASSERT_TRUE(fx.assets.ok()) << fx.assets.missing;
  const v::SceneObject& obj = fx.assets.objects[0];
  const v::PlanarTemplate tpl("graf", obj.texture, obj.width_m, obj.height_m);
  v::PlanarDetector det;
  det.add_template(tpl);
  v::RenderScene s;
  v::TexturedPlane p;
  p.texture = obj.texture;
  p.width_m = obj.width_m;
  p.height_m = obj.height_m;
  cv::Matx33d tilt;
  cv::Rodrigues(cv::Vec3d(0.35, 0.25, 0.1), tilt);
  p.r = tilt * cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  p.t_m = {0.0, 0.0, 0.6};
  p.id = 1;
  s.planes.push_back(p);
  s.depth.noise = true;
  s.depth.dropout = 0.01;
  s.depth.edge_band_px = 3;
  s.noise_seed = labmm::test::seed();
  // A finger over the middle of the right edge, 8 cm in front of the cover: it hides P_x.
  v::TexturedPlane finger;
  finger.texture = cv::Mat(32, 32, CV_8UC3, cv::Scalar(120, 150, 200));
  const double alpha = 0.87;
  finger.width_m = alpha * 0.05;
  finger.height_m = alpha * 0.04;
  finger.r = p.r;
  finger.t_m = alpha * (p.r * cv::Vec3d(obj.width_m / 2, 0.0, 0.0) + p.t_m);
  finger.id = 2;
  s.planes.push_back(finger);
  fx.renderer.render(s, fx.frame);
  const v::FrameView view{fx.frame.colour, fx.frame.depth_mm, 0.001, fx.camera};
  const v::Detection d = det.detect(view);
  ASSERT_TRUE(d.detected) << v::to_string(d.gate);
  ASSERT_TRUE(d.has_pose);
  EXPECT_LT(cv::norm(d.pose.t_m - p.t_m) * 1000.0, 2.0);
  EXPECT_LT(v::rotation_error_deg(d.pose.r, p.r), 0.5);
  v::PoseInput in;
  in.tpl = &tpl;
  in.camera = fx.camera;
  in.h = d.h;
  in.template_points = &d.template_points;
  in.image_points = &d.image_points;
  in.depth = fx.frame.depth_mm;
  v::ObjectPose a;
  ASSERT_TRUE(v::estimate_pose_three_point(in, a));
  EXPECT_GT(v::rotation_error_deg(a.r, p.r), 5.0) << "the 3-point method should see the finger";
}
