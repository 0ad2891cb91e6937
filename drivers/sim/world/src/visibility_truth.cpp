#include "labmm/drivers/sim/world/visibility_truth.hpp"

#include <algorithm>

#include "depth_test_rows.hpp"
#include "plane_raster.hpp"

namespace labmm::drivers::sim::world {

namespace {

constexpr double kFarM = 20.0;  // as FastPlaneRenderer's background

// What wins a pixel, as far as the truth cares: the target, a plane of the hider's id, another
// plane, or the background. Ties go to the earlier plane through the z-test alone (a later plane
// must be strictly nearer), so the marks need not be plane indices. The z-test is the renderer's
// own (depth_test_rows.hpp), so both win the same pixels.
constexpr std::uint16_t kBackground = 0;
constexpr std::uint16_t kTarget = 1;
constexpr std::uint16_t kHider = 2;
constexpr std::uint16_t kOther = 3;

// The target's pixels over [us, ue], and whether a hider won any.
__attribute__((target_clones("avx2", "default"))) int count_span(
    const std::uint16_t* __restrict won, int us, int ue, int& hiders) {
  int target = 0;
  int hider = 0;
  for (int u = us; u <= ue; ++u) {
    target += won[u] == kTarget ? 1 : 0;
    hider += won[u] == kHider ? 1 : 0;
  }
  hiders += hider;
  return target;
}

// Whether the plane with 1/Z = c + a0·u is clearly farther than the target (1/Z = tc + ta0·u) at
// u. The margin covers the float the renderer stores 1/Z in (relative error 6·10⁻⁸).
bool behind(double c, double a0, double tc, double ta0, int u) {
  constexpr double kMargin = 1e-5;
  return c + a0 * u < (tc + ta0 * u) * (1.0 - kMargin);
}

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
    std::uint16_t mark;
    int us = 0;  // this row's span of it within the target's
    int ue = -1;
    double c = 0.0;  // this row's 1/Z at u = 0
  };
  Other others[64];  // the cell has ~30 planes; more are ignored (never in the cell)
  std::size_t n_others = 0;
  std::size_t live[64];
  for (std::size_t i = 0; i < view.planes.size() && n_others < 64; ++i) {
    Other& o = others[n_others];
    if (!o.r.setup(k, kinv, view.planes[i], w, h)) {
      continue;
    }
    if (o.r.ub < t.ua || o.r.ua > t.ub || o.r.vb < t.va || o.r.va > t.vb) {
      continue;
    }
    o.mark = i == target ? kTarget : view.planes[i].id == hider_id ? kHider : kOther;
    ++n_others;
  }
  inv_depth_.resize(static_cast<std::size_t>(w));
  winner_.resize(static_cast<std::size_t>(w));
  const cv::Vec3d bg = kinv.t() * view.background_normal;
  const double d = view.background_d;
  const bool bg_seen = std::abs(d) > 1e-12;
  // The renderer's background: c + a0·u with c and a0 divided by d first.
  const double bg_a0 = bg_seen ? bg[0] / d : 0.0;
  const double far = 1.0 / kFarM;
  int hiders = 0;
  for (int v = t.va; v <= t.vb; ++v) {
    int cs = 0;
    int ce = -1;
    if (!t.row(v, cs, ce)) {
      continue;
    }
    const double tc = t.row_inv_depth(v);
    const double bc = bg_seen ? (bg[1] * v + bg[2]) / d : 0.0;
    // The planes that can win some of the span: a plane behind the target over the whole span
    // wins none of it (its 1/Z and the target's are affine in u, so the span's ends decide):
    // the table and the distractors under the book, mostly.
    std::size_t n_live = 0;
    for (std::size_t j = 0; j < n_others; ++j) {
      Other& o = others[j];
      o.us = 0;
      o.ue = -1;
      if (v < o.r.va || v > o.r.vb || !o.r.row(v, o.us, o.ue)) {
        continue;
      }
      o.us = std::max(o.us, cs);
      o.ue = std::min(o.ue, ce);
      o.c = o.r.row_inv_depth(v);
      if (o.ue < o.us || (o.mark != kTarget && behind(o.c, o.r.a[0], tc, t.a[0], o.us) &&
                          behind(o.c, o.r.a[0], tc, t.a[0], o.ue))) {
        continue;
      }
      live[n_live++] = j;
    }
    // Only the target left, in front of the background (max(affine, far) is convex, so the ends
    // decide again): it wins the whole span.
    if (n_live == 1 && behind(std::max(bc + bg_a0 * cs, far), 0.0, tc, t.a[0], cs) &&
        behind(std::max(bc + bg_a0 * ce, far), 0.0, tc, t.a[0], ce)) {
      out.target_px += ce - cs + 1;
      continue;
    }
    raster::background_row(inv_depth_.data(), cs, ce, bc, bg_a0, far);
    std::fill(winner_.begin() + cs, winner_.begin() + ce + 1, kBackground);
    for (std::size_t l = 0; l < n_live; ++l) {
      const Other& o = others[live[l]];
      raster::ztest_row(inv_depth_.data(), winner_.data(), o.us, o.ue, o.c, o.r.a[0], o.mark, true);
    }
    out.target_px += count_span(winner_.data(), cs, ce, hiders);
  }
  out.hidden_by_id = hiders > 0;
  return out;
}

}  // namespace labmm::drivers::sim::world
