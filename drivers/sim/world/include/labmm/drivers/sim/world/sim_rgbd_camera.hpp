#pragma once
// The wrist camera's RgbdSource: core/vision's SyntheticCamera contract (planes and background
// in the world frame, capture() from the camera's world pose, a per-frame noise seed, an
// optional post-process) over the FastPlaneRenderer instead of the generic RgbdRenderer.
#include <cstdint>
#include <functional>
#include <utility>

#include <opencv2/core.hpp>

#include "labmm/core/runtime/hal/rgbd_source.hpp"
#include "labmm/core/vision/render_scene.hpp"
#include "labmm/drivers/sim/world/fast_plane_renderer.hpp"

namespace labmm::drivers::sim::world {

class SimRgbdCamera : public core::runtime::RgbdSource {
 public:
  explicit SimRgbdCamera(core::vision::RenderScene world_scene);

  void capture(const cv::Matx33d& world_r_cam, const cv::Vec3d& world_t_cam, std::int64_t stamp_ns);
  core::runtime::FrameStatus try_next(core::runtime::RgbdFrame& frame) override;

  using PostProcess = std::function<void(core::vision::RenderedFrame& frame, std::uint64_t seed)>;
  void set_post_process(PostProcess post) { post_ = std::move(post); }

  const core::vision::RenderedFrame& last() const { return frame_; }
  core::vision::RenderScene& world() { return world_; }
  // The last view (planes in the camera frame): what a reference renderer would be given.
  const core::vision::RenderScene& view() const { return view_; }

 private:
  core::vision::RenderScene world_;
  core::vision::RenderScene view_;
  FastPlaneRenderer renderer_;
  core::vision::RenderedFrame frame_;
  std::int64_t stamp_ns_ = 0;
  std::uint64_t sequence_ = 0;
  bool fresh_ = false;
  PostProcess post_;
};

}  // namespace labmm::drivers::sim::world
