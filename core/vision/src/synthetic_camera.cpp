#include "labmm/core/vision/synthetic_camera.hpp"

#include <utility>

namespace labmm::core::vision {

SyntheticCamera::SyntheticCamera(RenderScene world_scene) : world_(std::move(world_scene)) {}

void SyntheticCamera::capture(const cv::Matx33d& world_r_cam, const cv::Vec3d& world_t_cam,
                              std::int64_t stamp_ns) {
  view_ = world_;
  view_.planes.clear();
  const cv::Matx33d cam_r_world = world_r_cam.t();
  for (const TexturedPlane& p : world_.planes) {
    TexturedPlane q = p;
    q.r = cam_r_world * p.r;
    q.t_m = cam_r_world * (p.t_m - world_t_cam);
    view_.planes.push_back(q);
  }
  // The background surface n·X = d is in the world too: n_c = R_cw n_w, d_c = d_w − n_w·t_wc.
  view_.background_normal = cam_r_world * world_.background_normal;
  view_.background_d = world_.background_d - world_.background_normal.dot(world_t_cam);
  view_.noise_seed = world_.noise_seed + sequence_ * 0x9E3779B97F4A7C15ULL;
  renderer_.render(view_, frame_);
  if (post_) {
    post_(frame_, view_.noise_seed);
  }
  stamp_ns_ = stamp_ns;
  ++sequence_;
  fresh_ = true;
}

runtime::FrameStatus SyntheticCamera::try_next(runtime::RgbdFrame& frame) {
  if (!fresh_) {
    return runtime::FrameStatus::kNoFrame;
  }
  fresh_ = false;
  frame.stamp_ns = stamp_ns_;
  frame.sequence = sequence_;
  frame.colour = {frame_.colour.data, frame_.colour.cols, frame_.colour.rows, 3,
                  static_cast<std::int32_t>(frame_.colour.step)};
  frame.depth = {reinterpret_cast<const std::uint16_t*>(frame_.depth_mm.data), frame_.depth_mm.cols,
                 frame_.depth_mm.rows, static_cast<std::int32_t>(frame_.depth_mm.step), 0.001};
  frame.intrinsics = {view_.camera.fx_px, view_.camera.fy_px, view_.camera.cx_px,
                      view_.camera.cy_px};
  return runtime::FrameStatus::kOk;
}

}  // namespace labmm::core::vision
