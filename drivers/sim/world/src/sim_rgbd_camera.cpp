#include "labmm/drivers/sim/world/sim_rgbd_camera.hpp"

#include "labmm/drivers/sim/world/state_hasher.hpp"

namespace labmm::drivers::sim::world {

SimRgbdCamera::SimRgbdCamera(core::vision::RenderScene world_scene)
    : world_(std::move(world_scene)), view_(world_) {}

void SimRgbdCamera::capture(const cv::Matx33d& world_r_cam, const cv::Vec3d& world_t_cam,
                            std::int64_t stamp_ns) {
  // The view's planes share the world's textures; only poses and sizes change per frame (no
  // reallocation after the first frame: the vectors keep their sizes).
  view_.planes.resize(world_.planes.size());
  const cv::Matx33d cam_r_world = world_r_cam.t();
  for (std::size_t i = 0; i < world_.planes.size(); ++i) {
    const core::vision::TexturedPlane& p = world_.planes[i];
    core::vision::TexturedPlane& q = view_.planes[i];
    if (q.texture.data != p.texture.data) {
      q.texture = p.texture;
    }
    q.width_m = p.width_m;
    q.height_m = p.height_m;
    q.id = p.id;
    q.r = cam_r_world * p.r;
    q.t_m = cam_r_world * (p.t_m - world_t_cam);
  }
  // n·X = d in the world: n_c = R_cw n_w, d_c = d_w − n_w·t_wc (as SyntheticCamera).
  view_.background_normal = cam_r_world * world_.background_normal;
  view_.background_d = world_.background_d - world_.background_normal.dot(world_t_cam);
  view_.noise_seed = world_.noise_seed + sequence_ * 0x9E3779B97F4A7C15ULL;
  stamp_ns_ = stamp_ns;
  ++sequence_;
  fresh_ = true;
  rendered_ = false;
}

const core::vision::RenderedFrame& SimRgbdCamera::render_latest() {
  if (!rendered_ && sequence_ > 0) {
    renderer_.render(view_, frame_);
    if (post_) {
      post_(frame_, view_.noise_seed);
    }
    rendered_ = true;
    ++renders_;
  }
  return frame_;
}

std::uint64_t SimRgbdCamera::capture_hash() const {
  StateHasher h;
  h.add(static_cast<std::uint64_t>(stamp_ns_));
  h.add(sequence_);
  h.add(view_.noise_seed);
  for (const core::vision::TexturedPlane& p : view_.planes) {
    for (int i = 0; i < 9; ++i) {
      h.add(p.r.val[i]);
    }
    for (int i = 0; i < 3; ++i) {
      h.add(p.t_m[i]);
    }
    h.add(p.width_m);
    h.add(p.height_m);
  }
  for (int i = 0; i < 3; ++i) {
    h.add(view_.background_normal[i]);
  }
  h.add(view_.background_d);
  return h.value();
}

core::runtime::FrameStatus SimRgbdCamera::try_next(core::runtime::RgbdFrame& frame) {
  if (!fresh_) {
    return core::runtime::FrameStatus::kNoFrame;
  }
  fresh_ = false;
  render_latest();
  frame.stamp_ns = stamp_ns_;
  frame.sequence = sequence_;
  frame.colour = {frame_.colour.data, frame_.colour.cols, frame_.colour.rows, 3,
                  static_cast<std::int32_t>(frame_.colour.step)};
  frame.depth = {reinterpret_cast<const std::uint16_t*>(frame_.depth_mm.data), frame_.depth_mm.cols,
                 frame_.depth_mm.rows, static_cast<std::int32_t>(frame_.depth_mm.step), 0.001};
  frame.intrinsics = {view_.camera.fx_px, view_.camera.fy_px, view_.camera.cx_px,
                      view_.camera.cy_px};
  return core::runtime::FrameStatus::kOk;
}

}  // namespace labmm::drivers::sim::world
