#pragma once
// The wrist camera's RgbdSource: core/vision's SyntheticCamera contract (planes and background
// in the world frame, capture() from the camera's world pose, a per-frame noise seed, an
// optional post-process) over the FastPlaneRenderer instead of the generic RgbdRenderer.
//
// Frames render on demand (INTERFACES.md §1): capture() only records what the frame needs (the
// view's poses, the stamp, the frame's noise seed, its sequence number); try_next() renders the
// newest capture if it has not been rendered yet. The pixels are a pure function of what capture()
// recorded, so a frame is the same bytes whether it is read at once or later, whichever frames
// were skipped before it, and a frame nobody reads costs nothing.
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
  // Renders the newest capture (if not rendered yet) and hands it out once.
  core::runtime::FrameStatus try_next(core::runtime::RgbdFrame& frame) override;

  using PostProcess = std::function<void(core::vision::RenderedFrame& frame, std::uint64_t seed)>;
  void set_post_process(PostProcess post) { post_ = std::move(post); }

  // The newest capture rendered (if not yet), without consuming it: for tests and tools.
  const core::vision::RenderedFrame& render_latest();
  // The last frame rendered (which need not be the newest capture).
  const core::vision::RenderedFrame& last() const { return frame_; }
  FastPlaneRenderer& renderer() { return renderer_; }
  core::vision::RenderScene& world() { return world_; }
  // The newest capture's view (planes in the camera frame): what a renderer is given.
  const core::vision::RenderScene& view() const { return view_; }
  std::uint64_t captures() const { return sequence_; }
  std::uint64_t renders() const { return renders_; }
  // A hash of everything the newest capture recorded (the frame's pixels are a function of it):
  // the world's state hash uses it instead of the pixels, so hashing renders nothing.
  std::uint64_t capture_hash() const;

 private:
  core::vision::RenderScene world_;
  core::vision::RenderScene view_;
  FastPlaneRenderer renderer_;
  core::vision::RenderedFrame frame_;
  std::int64_t stamp_ns_ = 0;
  std::uint64_t sequence_ = 0;
  bool fresh_ = false;     // a capture not yet handed out by try_next
  bool rendered_ = false;  // frame_ holds the newest capture
  std::uint64_t renders_ = 0;
  PostProcess post_;
};

}  // namespace labmm::drivers::sim::world
