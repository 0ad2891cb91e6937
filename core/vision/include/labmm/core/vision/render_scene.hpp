#pragma once
// What the synthetic RGB-D renderer draws: textured planes (the object, distractors, occluders)
// at 6-DoF poses in the camera optical frame, a background surface, and the sensor models.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/camera_intrinsics.hpp"

namespace labmm::core::vision {

struct TexturedPlane {
  cv::Mat texture;       // CV_8UC3 (BGR) or CV_8UC1; shared, not copied
  double width_m = 0.0;  // metric size of the whole texture image
  double height_m = 0.0;
  cv::Matx33d r = cv::Matx33d::eye();  // plane frame (as PlanarTemplate's) in the camera frame
  cv::Vec3d t_m{0.0, 0.0, 1.0};
  int id = 0;  // written to the id image where this plane is visible
};

struct PhotometricModel {
  double blur_sigma_px = 0.0;   // Gaussian (defocus)
  double motion_blur_px = 0.0;  // line kernel length
  double motion_blur_angle_deg = 0.0;
  double gain = 1.0;
  double bias = 0.0;             // digital numbers
  double vignetting = 0.0;       // brightness × (1 − v·r²), r = 1 at the image corner
  double read_noise_dn = 0.0;    // σ of the additive noise
  double shot_noise_gain = 0.0;  // σ² = gain × signal (DN)
  int jpeg_quality = 0;          // 0: no JPEG round trip
};

// A RealSense D435-like depth model (depth aligned to colour).
struct DepthModel {
  bool noise = false;
  double subpixel = 0.08;   // σ_Z = Z²·subpixel / (f·B)
  double focal_px = 424.0;  // depth imager focal length at 848 px width
  double baseline_m = 0.050;
  double dropout = 0.0;     // fraction of pixels with no measurement
  int edge_band_px = 0;     // invalid band beside depth discontinuities
  double scale_bias = 0.0;  // measured = true × (1 + scale_bias)
};

struct RenderScene {
  CameraIntrinsics camera;
  cv::Mat background;  // BGR image of any size (stretched), or empty: grey
  // Background surface n·X = d (n toward the camera, |n| = 1) in the camera frame.
  cv::Vec3d background_normal{0.0, 0.0, -1.0};
  double background_d = -1.5;
  std::vector<TexturedPlane> planes;
  PhotometricModel photometric;
  DepthModel depth;
  int supersample = 3;  // colour samples per pixel per axis
  std::uint64_t noise_seed = 1;
};

struct RenderedFrame {
  cv::Mat colour;        // CV_8UC3
  cv::Mat depth_mm;      // CV_16UC1, 0 = no measurement
  cv::Mat depth_true_m;  // CV_32FC1, exact depth at each pixel centre
  cv::Mat id;            // CV_16UC1, plane id visible at each pixel centre (0 = background)
};

}  // namespace labmm::core::vision
