#pragma once
// The simulation's wrist camera: an RgbdSource backed by the renderer. The simulation places
// textured planes in its world frame, and each time the camera moves it calls capture() with the
// camera's pose in that world (optical frame: x right, y down, z forward) and the frame's stamp;
// perception then reads the frame through the same hal interface as a real camera.
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/runtime/hal/rgbd_source.hpp"
#include "labmm/core/vision/render_scene.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"

namespace labmm::core::vision {

class SyntheticCamera : public runtime::RgbdSource {
 public:
  // `world_scene` holds the sensor models and the intrinsics; its planes and its background
  // surface are in the world frame.
  explicit SyntheticCamera(RenderScene world_scene);

  // Renders the view from `world_r_cam`, `world_t_cam` (the camera's pose in the world).
  // The noise seed advances with every frame, so a run is deterministic and frames differ.
  void capture(const cv::Matx33d& world_r_cam, const cv::Vec3d& world_t_cam, std::int64_t stamp_ns);

  runtime::FrameStatus try_next(runtime::RgbdFrame& frame) override;

  // Runs on every rendered frame before it is published, with the frame's noise seed: where a
  // simulation applies its own (faster, equivalent) sensor noise instead of the renderer's.
  // Unset by default (the renderer's output is published as it is).
  using PostProcess = std::function<void(RenderedFrame& frame, std::uint64_t noise_seed)>;
  void set_post_process(PostProcess post) { post_ = std::move(post); }

  const RenderedFrame& last() const { return frame_; }
  RenderScene& world() { return world_; }

 private:
  RenderScene world_;
  RenderScene view_;
  RgbdRenderer renderer_;
  RenderedFrame frame_;
  std::int64_t stamp_ns_ = 0;
  std::uint64_t sequence_ = 0;
  bool fresh_ = false;
  PostProcess post_;
};

}  // namespace labmm::core::vision
