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

}  // namespace

DepthRegistration::DepthRegistration(const DepthRegistrationConfig& config) : config_(config) {
  const rt::PinholeIntrinsics& k = config_.depth_intrinsics;
  ray_x_.resize(static_cast<std::size_t>(config_.depth_width_px) + 1);
  ray_y_.resize(static_cast<std::size_t>(config_.depth_height_px) + 1);
  // Pixel u spans [u - 0.5, u + 0.5]: edge i is at i - 0.5.
  for (std::size_t i = 0; i < ray_x_.size(); ++i) {
    ray_x_[i] = (static_cast<double>(i) - 0.5 - k.cx_px) / k.fx_px;
  }
  for (std::size_t i = 0; i < ray_y_.size(); ++i) {
    ray_y_[i] = (static_cast<double>(i) - 0.5 - k.cy_px) / k.fy_px;
  }
  out_.assign(static_cast<std::size_t>(config_.colour_width_px) *
                  static_cast<std::size_t>(config_.colour_height_px),
              0);
}

const std::vector<std::uint16_t>& DepthRegistration::register_depth(const rt::DepthView16& depth,
                                                                    double depth_unit_m) {
  std::fill(out_.begin(), out_.end(), 0);
  if (depth.data == nullptr || depth.width != config_.depth_width_px ||
      depth.height != config_.depth_height_px || depth_unit_m <= 0.0) {
    return out_;
  }
  const Eigen::Matrix3d r = config_.colour_T_depth.linear();
  const Eigen::Vector3d t = config_.colour_T_depth.translation();
  const rt::PinholeIntrinsics& kc = config_.colour_intrinsics;
  const int cw = config_.colour_width_px;
  const int ch = config_.colour_height_px;
  // The first and last colour pixel whose centre lies in [lo, hi] (widened), clipped.
  const auto span = [](double lo, double hi, int size, int& first, int& last) {
    first = std::max(0, static_cast<int>(std::ceil(lo - kMarginPx)));
    last = std::min(size - 1, static_cast<int>(std::ceil(hi + kMarginPx)) - 1);
  };
  for (int v = 0; v < depth.height; ++v) {
    const auto* row =
        reinterpret_cast<const std::uint16_t*>(reinterpret_cast<const std::uint8_t*>(depth.data) +
                                               static_cast<std::ptrdiff_t>(depth.stride_bytes) * v);
    const double ya = ray_y_[static_cast<std::size_t>(v)];
    const double yb = ray_y_[static_cast<std::size_t>(v) + 1];
    for (int u = 0; u < depth.width; ++u) {
      if (row[u] == 0) continue;
      const double z = row[u] * depth_unit_m;
      const double xa = ray_x_[static_cast<std::size_t>(u)];
      const double xb = ray_x_[static_cast<std::size_t>(u) + 1];
      // The pixel's corners at depth z, in the colour camera's frame. The centre is their mean
      // (the map is affine), so its depth is the mean of theirs.
      const Eigen::Vector3d a = r * Eigen::Vector3d(xa * z, ya * z, z) + t;
      const Eigen::Vector3d b = r * Eigen::Vector3d(xb * z, yb * z, z) + t;
      if (a.z() <= 0.0 || b.z() <= 0.0) continue;  // behind the colour camera
      const double ua = kc.fx_px * a.x() / a.z() + kc.cx_px;
      const double ub = kc.fx_px * b.x() / b.z() + kc.cx_px;
      const double va = kc.fy_px * a.y() / a.z() + kc.cy_px;
      const double vb = kc.fy_px * b.y() / b.z() + kc.cy_px;
      int u0 = 0, u1 = 0, v0 = 0, v1 = 0;
      span(std::min(ua, ub), std::max(ua, ub), cw, u0, u1);
      span(std::min(va, vb), std::max(va, vb), ch, v0, v1);
      if (u0 > u1 || v0 > v1) continue;
      const double counts = std::round(0.5 * (a.z() + b.z()) / depth_unit_m);
      const auto d = static_cast<std::uint16_t>(std::clamp(counts, 1.0, 65535.0));
      for (int y = v0; y <= v1; ++y) {
        std::uint16_t* out = out_.data() + static_cast<std::ptrdiff_t>(y) * cw;
        for (int x = u0; x <= u1; ++x) {
          if (out[x] == 0 || d < out[x]) out[x] = d;  // the nearer surface hides the farther
        }
      }
    }
  }
  return out_;
}

}  // namespace labmm::drivers::camera
