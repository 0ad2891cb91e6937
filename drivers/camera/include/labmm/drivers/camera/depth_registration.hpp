#pragma once
// DepthRegistration: puts a depth image taken by a depth camera into the colour camera's pixels
// ("aligned" depth), given both cameras' pinhole intrinsics and the rigid transform between
// them. A RealSense D4xx over uvcvideo delivers depth in its depth imager's frame (the left IR
// camera: another centre, focal length and often size than the colour camera's, about 15 mm
// beside it); only librealsense aligns it, on the host. This does the same reprojection here.
//
// Each depth pixel (u, v) with depth z covers the square (u ± ½, v ± ½). Its two corners, at
// depth z, are moved into the colour camera's frame and projected; every colour pixel whose
// centre lies in the projected box gets z' (the point's depth in the colour frame) unless a
// nearer surface already landed there (z-buffer; depths within 2 % are one surface, and there
// the sample whose centre lands nearest wins, so a slope is not biased towards the camera). So
// a surface sampled more coarsely by the depth camera leaves no holes, an occluded one does not
// show through, and pixels nothing lands on stay 0 ("no measurement"), as the RgbdFrame
// convention says.
//
// register_depth() does not allocate (the output and the per-column/row rays are made at
// construction); it is a few milliseconds for VGA on one core, in the camera thread.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "labmm/core/runtime/hal/rgbd_source.hpp"

namespace labmm::drivers::camera {

struct DepthRegistrationConfig {
  core::runtime::PinholeIntrinsics depth_intrinsics;
  int depth_width_px = 640;
  int depth_height_px = 480;
  core::runtime::PinholeIntrinsics colour_intrinsics;
  int colour_width_px = 640;
  int colour_height_px = 480;
  // A point in the depth camera's optical frame, expressed in the colour camera's (metres).
  Eigen::Isometry3d colour_T_depth = Eigen::Isometry3d::Identity();
};

class DepthRegistration {
 public:
  explicit DepthRegistration(const DepthRegistrationConfig& config);

  // Reprojects `depth` (depth_width_px x depth_height_px, counts of depth_unit_m) into the
  // colour image; the result (colour size, same unit, rows colour_width_px apart) stays valid
  // until the next call. A view of another size gives an all-zero image.
  const std::vector<std::uint16_t>& register_depth(const core::runtime::DepthView16& depth,
                                                   double depth_unit_m);

  const DepthRegistrationConfig& config() const { return config_; }

 private:
  DepthRegistrationConfig config_;
  // R (x, 0, 0) at the depth pixels' column edges (width + 1) and R (0, y, 1) at the row edges
  // (height + 1), x = (u - cx) / fx, y = (v - cy) / fy: a corner's ray in the colour frame is a
  // sum of two of them.
  std::vector<Eigen::Vector3d> col_rays_;
  std::vector<Eigen::Vector3d> row_rays_;
  std::vector<std::uint16_t> out_;
  std::vector<float> centre_d2_;  // squared distance from each pixel to its sample's centre
};

}  // namespace labmm::drivers::camera
