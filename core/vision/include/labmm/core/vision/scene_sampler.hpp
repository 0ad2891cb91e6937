#pragma once
// The perception benchmark's scene generator: seeded random scenes (single frames and moving
// sequences) for the renderer, with their ground truth. Textures come in from the caller (the
// benchmark and tests load real photos from Debian's opencv-doc).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/camera_intrinsics.hpp"
#include "labmm/core/vision/render_scene.hpp"
#include "labmm/core/vision/seeded_rng.hpp"

namespace labmm::core::vision {

struct SceneObject {
  cv::Mat texture;  // also the detector's template image
  double width_m = 0.24;
  double height_m = 0.17;
};

struct SamplerConfig {
  double min_distance_m = 0.3;
  double max_distance_m = 1.0;
  double max_tilt_deg = 45.0;    // between the cover's normal and the line of sight
  double absent_fraction = 0.2;  // single frames without the object
  double occlusion_probability = 0.25;
  double min_occlusion = 0.10;  // fraction of the cover hidden by a closer patch
  double max_occlusion = 0.30;
  int max_distractors = 2;
  bool clutter = true;       // background photos and distractor planes
  bool photometric = true;   // blur, gain, vignetting, noise, JPEG
  bool depth_noise = true;   // the D435-like model
  int sequence_frames = 60;  // moving-object sequences
  double fps = 30.0;
};

struct SceneTruth {
  bool present = false;
  int object_index = -1;
  cv::Matx33d r = cv::Matx33d::eye();
  cv::Vec3d t_m{0.0, 0.0, 0.0};
  cv::Matx33d h = cv::Matx33d::eye();  // template pixels → image pixels
  double occluded_fraction = 0.0;
};

struct SampledScene {
  RenderScene scene;
  SceneTruth truth;
};

class SceneSampler {
 public:
  SceneSampler(CameraIntrinsics camera, std::vector<SceneObject> objects,
               std::vector<cv::Mat> backgrounds, std::vector<cv::Mat> distractors,
               SamplerConfig config = {});

  // One independent frame (the object absent with probability absent_fraction).
  SampledScene sample_frame(SeededRng& rng) const;
  // A moving object: smooth 6-DoF motion at the configured frame rate, one occlusion event of
  // 10–30 % and one stretch where the object is out of view (loss and re-acquisition).
  std::vector<SampledScene> sample_sequence(SeededRng& rng) const;

  const std::vector<SceneObject>& objects() const { return objects_; }
  const CameraIntrinsics& camera() const { return camera_; }

  // A pose of `object` fully in view at a distance and tilt within the configured ranges.
  bool sample_object_pose(SeededRng& rng, int object, cv::Matx33d& r, cv::Vec3d& t) const;
  bool pose_ok(int object, const cv::Matx33d& r, const cv::Vec3d& t) const;

 private:
  void base_scene(SeededRng& rng, RenderScene& s, double object_distance) const;
  void place_object(int object, const cv::Matx33d& r, const cv::Vec3d& t, SampledScene& out) const;
  void add_occluder(SeededRng& rng, double fraction, int side, SampledScene& out) const;
  PhotometricModel sample_photometric(SeededRng& rng) const;
  DepthModel sample_depth(SeededRng& rng) const;

  CameraIntrinsics camera_;
  std::vector<SceneObject> objects_;
  std::vector<cv::Mat> backgrounds_;
  std::vector<cv::Mat> distractors_;
  std::vector<cv::Mat> occluder_textures_;
  SamplerConfig config_;
};

}  // namespace labmm::core::vision
