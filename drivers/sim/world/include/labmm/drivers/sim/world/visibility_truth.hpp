#pragma once
// Ground truth of what the camera sees of one plane (the book's cover), from the scene's geometry
// alone: no frame is rendered for it. Over the rows of the target plane's own pixels, it repeats
// FastPlaneRenderer's z-test (the same plane order, the same affine 1/Z, the same
// nearer-plane-wins rule) with no texture, so it counts exactly the pixels the rendered id image
// would give the target, and finds whether a plane of another given id (the fingers) wins a pixel
// whose ray meets the target's rectangle. Cost: the target's pixels × the planes that overlap it
// (vectorised row kernels: ~0.05 ms for a cover that fills half the image), against a whole
// frame's render.
#include <cstdint>
#include <vector>

#include "labmm/core/vision/render_scene.hpp"

namespace labmm::drivers::sim::world {

struct Visibility {
  std::int64_t target_px = 0;  // pixels where the target plane is the nearest surface
  bool hidden_by_id = false;   // a plane of `hider_id` is in front of the target somewhere
};

class VisibilityTruth {
 public:
  // `view` is in the camera frame (as FastPlaneRenderer::render's); `target` indexes view.planes.
  Visibility measure(const core::vision::RenderScene& view, std::size_t target, int hider_id);

 private:
  std::vector<float> inv_depth_;       // one row of the target's interval
  std::vector<std::uint16_t> winner_;  // what won each pixel of the row (visibility_truth.cpp)
};

}  // namespace labmm::drivers::sim::world
