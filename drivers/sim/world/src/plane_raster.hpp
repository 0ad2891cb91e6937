#pragma once
// One textured plane's raster set-up, shared by FastPlaneRenderer (which draws it) and
// VisibilityTruth (which only needs who wins each pixel): the plane's inverse depth
// 1/Z = a·[u v 1] and its texture homography's rows are affine in the pixel, so the pixels of an
// image row that fall inside the texture's rectangle and in front of the camera form one interval,
// found from six affine inequalities with no per-pixel division. Internal to drivers/sim/world.
#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/core.hpp>

#include "labmm/core/vision/render_scene.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"

namespace labmm::drivers::sim::world {

struct PlaneRaster {
  cv::Matx33d hinv;  // image → texture
  cv::Vec3d a;       // 1/Z = a[0]·u + a[1]·v + a[2]
  double tw = 0.0;   // texture size in texels
  double th = 0.0;
  double sg = 1.0;  // the sign that makes the homogeneous w positive in front of the camera
  int ua = 0;       // the clipped image box that can hold the plane's pixels
  int ub = -1;
  int va = 0;
  int vb = -1;

  // False when the plane draws nothing (no texture, zero size, edge-on, behind the camera or
  // outside the image).
  bool setup(const cv::Matx33d& k, const cv::Matx33d& kinv, const core::vision::TexturedPlane& p,
             int w, int h) {
    if (p.texture.empty() || !(p.width_m > 0.0) || !(p.height_m > 0.0)) {
      return false;
    }
    const cv::Matx33d hp = core::vision::RgbdRenderer::plane_homography(k, p);
    hinv = hp.inv();
    const cv::Vec3d n(p.r(0, 2), p.r(1, 2), p.r(2, 2));
    const double c = n.dot(p.t_m);
    if (std::abs(c) < 1e-12) {
      return false;  // seen edge-on through the optical centre
    }
    a = (kinv.t() * n) * (1.0 / c);
    tw = p.texture.cols;
    th = p.texture.rows;
    // The image bounding box of the plane's rectangle clipped to z ≥ 1 mm (RgbdRenderer scans
    // the whole image when a corner is behind the camera; most of the cell's planes are, for a
    // camera among them, so clipping is most of the speed-up).
    double x0 = 1e18;
    double y0 = 1e18;
    double x1 = -1e18;
    double y1 = -1e18;
    const double hx = p.width_m * 0.5;
    const double hy = p.height_m * 0.5;
    std::array<cv::Vec3d, 4> q;
    const std::array<double, 4> sx = {-hx, hx, hx, -hx};
    const std::array<double, 4> sy = {-hy, -hy, hy, hy};
    for (std::size_t i = 0; i < 4; ++i) {
      q[i] = p.r * cv::Vec3d(sx[i], sy[i], 0.0) + p.t_m;
    }
    constexpr double kNearM = 1e-3;
    auto add = [&](const cv::Vec3d& x) {
      const double px = k(0, 0) * x[0] / x[2] + k(0, 2);
      const double py = k(1, 1) * x[1] / x[2] + k(1, 2);
      x0 = std::min(x0, px);
      y0 = std::min(y0, py);
      x1 = std::max(x1, px);
      y1 = std::max(y1, py);
    };
    for (std::size_t i = 0; i < 4; ++i) {
      const cv::Vec3d& e0 = q[i];
      const cv::Vec3d& e1 = q[(i + 1) % 4];
      if (e0[2] >= kNearM) {
        add(e0);
      }
      if ((e0[2] >= kNearM) != (e1[2] >= kNearM)) {
        const double f = (kNearM - e0[2]) / (e1[2] - e0[2]);
        add(e0 + (e1 - e0) * f);
      }
    }
    if (!(x1 >= x0) || !(y1 >= y0)) {
      return false;  // wholly behind the camera
    }
    // One pixel of margin: the texture's outer half-pixels and rounding.
    const int u0 = static_cast<int>(std::floor(std::clamp(x0 - 1.0, -1.0, w + 1.0)));
    const int v0 = static_cast<int>(std::floor(std::clamp(y0 - 1.0, -1.0, h + 1.0)));
    const int u1 = static_cast<int>(std::ceil(std::clamp(x1 + 1.0, -1.0, w + 1.0)));
    const int v1 = static_cast<int>(std::ceil(std::clamp(y1 + 1.0, -1.0, h + 1.0)));
    if (u1 < 0 || v1 < 0 || u0 > w - 1 || v0 > h - 1) {
      return false;
    }
    ua = std::max(u0, 0);
    ub = std::min(u1, w - 1);
    va = std::max(v0, 0);
    vb = std::min(v1, h - 1);
    const double proj = hinv(2, 0) * a[0] + hinv(2, 1) * a[1] + hinv(2, 2) * a[2];
    sg = proj >= 0.0 ? 1.0 : -1.0;  // w = k·(1/Z): the sign of k
    return true;
  }

  // 1/Z at (u, v) = row_inv_depth(v) + a[0]·u: evaluated this way (not as a running sum) by
  // both FastPlaneRenderer and VisibilityTruth, so their z-tests agree bit for bit.
  double row_inv_depth(int v) const { return a[1] * v + a[2]; }

  // Row v's pixels inside the texture's rectangle and in front of the camera: [us, ue] within
  // [ua, ub]; false when there are none. With the homogeneous w made positive (its sign is 1/Z's,
  // constant), every condition tx ≥ −0.5, tx < tw − 0.5, … is affine in u.
  bool row(int v, int& us, int& ue) const {
    const double nx0 = hinv(0, 1) * v + hinv(0, 2);
    const double ny0 = hinv(1, 1) * v + hinv(1, 2);
    const double nw0 = sg * (hinv(2, 1) * v + hinv(2, 2));
    const double dx = hinv(0, 0) * sg;
    const double dy = hinv(1, 0) * sg;
    const double dw = hinv(2, 0) * sg;
    const double px = nx0 * sg;
    const double py = ny0 * sg;
    double lo = ua;
    double hi = ub;
    auto keep = [&](double p0, double q) {  // p0 + q·u ≥ 0
      if (q > 0.0) {
        lo = std::max(lo, -p0 / q);
      } else if (q < 0.0) {
        hi = std::min(hi, -p0 / q);
      } else if (p0 < 0.0) {
        hi = lo - 1.0;
      }
    };
    keep(nw0, dw);
    keep(a[1] * v + a[2], a[0]);
    keep(px + 0.5 * nw0, dx + 0.5 * dw);
    keep(py + 0.5 * nw0, dy + 0.5 * dw);
    keep((tw - 0.5) * nw0 - px, (tw - 0.5) * dw - dx);
    keep((th - 0.5) * nw0 - py, (th - 0.5) * dw - dy);
    if (!(hi >= lo)) {
      return false;
    }
    us = static_cast<int>(std::ceil(lo));
    ue = static_cast<int>(std::floor(hi));
    return ue >= us;
  }
};

}  // namespace labmm::drivers::sim::world
