#include "labmm/drivers/camera/depth_registration.hpp"

#include <algorithm>
#include <cmath>

namespace labmm::drivers::camera {

namespace rt = core::runtime;

namespace {

// Each projected box is widened by this much (colour pixels) on every side: two neighbouring
// depth pixels at slightly different depths project their shared edge to slightly different
// places, and without the margin a colour pixel centre could fall in the sliver between them.
// It is below half a pixel, so with equal cameras every pixel lands on exactly itself.
constexpr double kMarginPx = 0.1;
// Two samples on one colour pixel whose depths differ by less than this fraction belong to one
// surface (neighbours on a slope); further apart, the nearer one is an occluder.
constexpr double kSameSurface = 0.02;

}  // namespace

DepthRegistration::DepthRegistration(const DepthRegistrationConfig& config) : config_(config) {
  const rt::PinholeIntrinsics& k = config_.depth_intrinsics;
  const Eigen::Matrix3d r = config_.colour_T_depth.linear();
  // Pixel u spans [u - 0.5, u + 0.5]: edge i is at i - 0.5. R (x, y, 1) = x R0 + (y R1 + R2).
  col_rays_.resize(static_cast<std::size_t>(config_.depth_width_px) + 1);
  row_rays_.resize(static_cast<std::size_t>(config_.depth_height_px) + 1);
  for (std::size_t i = 0; i < col_rays_.size(); ++i) {
    col_rays_[i] = (static_cast<double>(i) - 0.5 - k.cx_px) / k.fx_px * r.col(0);
  }
  for (std::size_t i = 0; i < row_rays_.size(); ++i) {
    row_rays_[i] = (static_cast<double>(i) - 0.5 - k.cy_px) / k.fy_px * r.col(1) + r.col(2);
  }
  out_.assign(static_cast<std::size_t>(config_.colour_width_px) *
                  static_cast<std::size_t>(config_.colour_height_px),
              0);
  centre_d2_.assign(out_.size(), 0.0F);
}

const std::vector<std::uint16_t>& DepthRegistration::register_depth(const rt::DepthView16& depth,
                                                                    double depth_unit_m) {
  std::fill(out_.begin(), out_.end(), 0);
  std::fill(centre_d2_.begin(), centre_d2_.end(), 0.0F);
  if (depth.data == nullptr || depth.width != config_.depth_width_px ||
      depth.height != config_.depth_height_px || depth_unit_m <= 0.0) {
    return out_;
  }
  const Eigen::Vector3d t = config_.colour_T_depth.translation();
  const rt::PinholeIntrinsics& kc = config_.colour_intrinsics;
  const int cw = config_.colour_width_px;
  const int ch = config_.colour_height_px;
  // ceil for the values here (projected coordinates, far inside int's range): std::ceil is a
  // library call on the x86-64 baseline (no SSE4.1 rounding instruction).
  const auto ceil_int = [](double x) {
    const int i = static_cast<int>(x);
    return i < x ? i + 1 : i;
  };
  // The first and last colour pixel whose centre lies in [lo, hi] (widened), clipped.
  const auto span = [&ceil_int](double lo, double hi, int size, int& first, int& last) {
    first = std::max(0, ceil_int(lo - kMarginPx));
    last = std::min(size - 1, ceil_int(hi + kMarginPx) - 1);
  };
  for (int v = 0; v < depth.height; ++v) {
    const auto* row =
        reinterpret_cast<const std::uint16_t*>(reinterpret_cast<const std::uint8_t*>(depth.data) +
                                               static_cast<std::ptrdiff_t>(depth.stride_bytes) * v);
    const Eigen::Vector3d& row_a = row_rays_[static_cast<std::size_t>(v)];
    const Eigen::Vector3d& row_b = row_rays_[static_cast<std::size_t>(v) + 1];
    for (int u = 0; u < depth.width; ++u) {
      if (row[u] == 0) continue;
      const double z = row[u] * depth_unit_m;
      // The pixel's corners at depth z, in the colour camera's frame: R (x z, y z, z) + t, with
      // R (x, y, 1) split into a column part and a row part made at construction. The centre
      // is their mean (the map is affine), so its depth is the mean of theirs.
      const Eigen::Vector3d a = z * (col_rays_[static_cast<std::size_t>(u)] + row_a) + t;
      const Eigen::Vector3d b = z * (col_rays_[static_cast<std::size_t>(u) + 1] + row_b) + t;
      if (a.z() <= 0.0 || b.z() <= 0.0) continue;  // behind the colour camera
      const double ia = 1.0 / a.z(), ib = 1.0 / b.z();
      const double ua = kc.fx_px * a.x() * ia + kc.cx_px;
      const double ub = kc.fx_px * b.x() * ib + kc.cx_px;
      const double va = kc.fy_px * a.y() * ia + kc.cy_px;
      const double vb = kc.fy_px * b.y() * ib + kc.cy_px;
      int u0 = 0, u1 = 0, v0 = 0, v1 = 0;
      span(std::min(ua, ub), std::max(ua, ub), cw, u0, u1);
      span(std::min(va, vb), std::max(va, vb), ch, v0, v1);
      if (u0 > u1 || v0 > v1) continue;
      const double counts = 0.5 * (a.z() + b.z()) / depth_unit_m + 0.5;  // rounded below
      const auto d = static_cast<std::uint16_t>(std::clamp(counts, 1.0, 65535.0));
      const double uc = 0.5 * (ua + ub), vc = 0.5 * (va + vb);  // where the sample's centre lands
      const auto same_surface = static_cast<int>(kSameSurface * d) + 1;
      for (int y = v0; y <= v1; ++y) {
        std::uint16_t* out = out_.data() + static_cast<std::ptrdiff_t>(y) * cw;
        float* d2 = centre_d2_.data() + static_cast<std::ptrdiff_t>(y) * cw;
        for (int x = u0; x <= u1; ++x) {
          const auto dist2 = static_cast<float>((uc - x) * (uc - x) + (vc - y) * (vc - y));
          const int diff = static_cast<int>(d) - static_cast<int>(out[x]);
          // Nothing yet, or a nearer surface (it hides the farther: z-buffer), or on the same
          // surface a sample whose centre is nearer to this pixel's: taking the nearest depth
          // there would bias a slope towards the camera.
          if (out[x] == 0 || diff < -same_surface || (diff <= same_surface && dist2 < d2[x])) {
            out[x] = d;
            d2[x] = dist2;
          }
        }
      }
    }
  }
  return out_;
}

}  // namespace labmm::drivers::camera
