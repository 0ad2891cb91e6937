#include "labmm/drivers/sim/world/visibility_truth.hpp"

#include <algorithm>

#include "plane_raster.hpp"

namespace labmm::drivers::sim::world {

namespace {
constexpr double kFarM = 20.0;  // as FastPlaneRenderer's background
}  // namespace

Visibility VisibilityTruth::measure(const core::vision::RenderScene& view, std::size_t target,
                                    int hider_id) {
  Visibility out;
  const int w = view.camera.width_px;
  const int h = view.camera.height_px;
  const cv::Matx33d k(view.camera.fx_px, 0.0, view.camera.cx_px, 0.0, view.camera.fy_px,
                      view.camera.cy_px, 0.0, 0.0, 1.0);
  const cv::Matx33d kinv = k.inv();
  PlaneRaster t;
  if (target >= view.planes.size() || !t.setup(k, kinv, view.planes[target], w, h)) {
    return out;
  }
  // The other planes that can cover some of the target's box, in the scene's order (the order
  // decides ties, as in the renderer).
  struct Other {
    PlaneRaster r;
    std::size_t index;
  };
  Other others[64];  // the cell has ~30 planes; more are ignored (never in the cell)
  std::size_t n_others = 0;
  for (std::size_t i = 0; i < view.planes.size() && n_others < 64; ++i) {
    Other& o = others[n_others];
    if (!o.r.setup(k, kinv, view.planes[i], w, h)) {
      continue;
    }
    if (o.r.ub < t.ua || o.r.ua > t.ub || o.r.vb < t.va || o.r.va > t.vb) {
      continue;
    }
    o.index = i;
    ++n_others;
  }
  inv_depth_.resize(static_cast<std::size_t>(w));
  winner_.resize(static_cast<std::size_t>(w));
  const cv::Vec3d bg = kinv.t() * view.background_normal;
  const double d = view.background_d;
  const double far = 1.0 / kFarM;
  for (int v = t.va; v <= t.vb; ++v) {
    int cs = 0;
    int ce = -1;
    if (!t.row(v, cs, ce)) {
      continue;
    }
    for (int u = cs; u <= ce; ++u) {
      // The renderer's background: c + a0·u with c and a0 divided by d first.
      const double iz = std::abs(d) > 1e-12 ? (bg[1] * v + bg[2]) / d + bg[0] / d * u : 0.0;
      inv_depth_[static_cast<std::size_t>(u)] = static_cast<float>(iz > far ? iz : far);
      winner_[static_cast<std::size_t>(u)] = 0;
    }
    for (std::size_t j = 0; j < n_others; ++j) {
      const PlaneRaster& r = others[j].r;
      if (v < r.va || v > r.vb) {
        continue;
      }
      int us = 0;
      int ue = -1;
      if (!r.row(v, us, ue)) {
        continue;
      }
      us = std::max(us, cs);
      ue = std::min(ue, ce);
      const auto mark = static_cast<std::uint16_t>(others[j].index + 1);
      const double c = r.row_inv_depth(v);
      for (int u = us; u <= ue; ++u) {
        const double iz = c + r.a[0] * u;
        auto& best = inv_depth_[static_cast<std::size_t>(u)];
        if (iz > static_cast<double>(best)) {
          best = static_cast<float>(iz);
          winner_[static_cast<std::size_t>(u)] = mark;
        }
      }
    }
    const auto target_mark = static_cast<std::uint16_t>(target + 1);
    for (int u = cs; u <= ce; ++u) {
      const std::uint16_t m = winner_[static_cast<std::size_t>(u)];
      if (m == target_mark) {
        ++out.target_px;
      } else if (m != 0 && view.planes[m - 1U].id == hider_id) {
        out.hidden_by_id = true;
      }
    }
  }
  return out;
}

}  // namespace labmm::drivers::sim::world
