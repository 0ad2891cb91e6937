#pragma once
// The wrist camera's renderer: the same scene and the same pictures as core/vision's RgbdRenderer
// at supersample 1 (exact plane depths at pixel centres, bilinear texture samples, nearest plane
// wins), ~10× faster for the few large planes of the cell. Why it is faster: a plane's inverse
// depth 1/Z = a·u + b·v + c and its texture homography's numerators are affine in the pixel, so
// each row is filled with additions; the z-test runs on 1/Z before any division or texture read;
// colour stays 8-bit; blur, gain and vignetting run on 8-bit images with a precomputed
// per-pixel factor. No threads, no global state: the same scene gives the same bytes.
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/render_scene.hpp"

namespace labmm::drivers::sim::world {

class FastPlaneRenderer {
 public:
  // `scene` is in the camera frame (as RgbdRenderer::render's). Uses scene.photometric's blur,
  // gain, bias and vignetting (not its noise: FastSensorNoise adds that) and scene.depth's
  // edge band (not its noise). Buffers are reused when the sizes match.
  void render(const core::vision::RenderScene& scene, core::vision::RenderedFrame& out);

  // On: render() stops after the blur and leaves gain, vignetting and bias to the caller's
  // post-process (FastSensorNoise folds them into its pass over the same pixels).
  void set_gain_in_post_process(bool on) { gain_in_post_ = on; }

 private:
  void photometric(const core::vision::PhotometricModel& m, cv::Mat& colour);

  cv::Mat inv_depth_;
  cv::Mat mask_;  // CV_8UC1 pixels won by the plane being drawn
  cv::Mat
      warped_;  // its texture warped over their box  // CV_32FC1 1/Z of the nearest surface so far
  cv::Mat blurred_;
  std::vector<unsigned char> invalid_;  // a row's edge band
  cv::Mat vignette_;                    // CV_32FC3 gain × (1 − v·r²) per pixel
  cv::Mat scratch_;                     // CV_32FC3
  double vignette_v_ = -1.0;
  double vignette_gain_ = -1.0;
  int vignette_w_ = 0;
  int vignette_h_ = 0;
  bool gain_in_post_ = false;
};

}  // namespace labmm::drivers::sim::world
