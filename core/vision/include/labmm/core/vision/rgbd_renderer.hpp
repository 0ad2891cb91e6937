#pragma once
// The deterministic synthetic RGB-D renderer: the perception benchmark's generator, and the
// simulation's wrist camera (it calls render() with the camera's pose folded into the planes).
// Each plane is drawn by the exact homography H = K [r1 r2 t] A (A: texture pixels → plane
// metres), supersampled, with a z-buffer of exact depths Z(u, v) = (r3·t) / (r3·K⁻¹[u v 1]ᵀ).
// Sensor effects come after, from a generator seeded by the scene. No clock, no global RNG.
#include "labmm/core/vision/render_scene.hpp"

namespace labmm::core::vision {

class RgbdRenderer {
 public:
  // Renders `scene` into `out` (buffers reused when the sizes match).
  void render(const RenderScene& scene, RenderedFrame& out);

  // The homography of a plane, texture pixels → image pixels, for camera `k`.
  static cv::Matx33d plane_homography(const cv::Matx33d& k, const TexturedPlane& p);

 private:
  cv::Mat colour_ss_;  // CV_32FC3 supersampled colour
  cv::Mat depth_ss_;   // CV_32FC1 supersampled z-buffer
  cv::Mat id_ss_;      // CV_16UC1
  cv::Mat background_ss_;
};

// Sensor models on a rendered frame (in place). Deterministic for a given seed.
void apply_photometric(const PhotometricModel& m, std::uint64_t seed, cv::Mat& colour);
void apply_depth_model(const DepthModel& m, std::uint64_t seed, const cv::Mat& depth_true_m,
                       cv::Mat& depth_mm);

}  // namespace labmm::core::vision
