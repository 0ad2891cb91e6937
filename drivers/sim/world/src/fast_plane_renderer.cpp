#include "labmm/drivers/sim/world/fast_plane_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/rgbd_renderer.hpp"

namespace labmm::drivers::sim::world {

namespace {

constexpr double kFarM = 20.0;  // RgbdRenderer's: no surface → 20 m

// Bilinear sample of an 8-bit texture at (x, y), pixel centres at integers, as RgbdRenderer's
// (clamped to the texture), rounded to 8 bits.
inline void sample(const cv::Mat& tex, double x, double y, unsigned char* out) {
  const int w = tex.cols;
  const int h = tex.rows;
  x = std::clamp(x, 0.0, w - 1.0);
  y = std::clamp(y, 0.0, h - 1.0);
  const int x0 = std::min(static_cast<int>(x), std::max(0, w - 2));
  const int y0 = std::min(static_cast<int>(y), std::max(0, h - 2));
  const int x1 = std::min(x0 + 1, w - 1);
  const int y1 = std::min(y0 + 1, h - 1);
  const auto fx = static_cast<float>(x - x0);
  const auto fy = static_cast<float>(y - y0);
  const int ch = tex.channels();
  const unsigned char* r0 = tex.ptr<unsigned char>(y0);
  const unsigned char* r1 = tex.ptr<unsigned char>(y1);
  for (int k = 0; k < 3; ++k) {
    const int c = ch == 3 ? k : 0;
    const auto a = static_cast<float>(r0[x0 * ch + c]);
    const auto b = static_cast<float>(r0[x1 * ch + c]);
    const auto cc = static_cast<float>(r1[x0 * ch + c]);
    const auto d = static_cast<float>(r1[x1 * ch + c]);
    const float top = a + fx * (b - a);
    const float bot = cc + fx * (d - cc);
    out[k] = static_cast<unsigned char>(top + fy * (bot - top) + 0.5F);
  }
}

}  // namespace

void FastPlaneRenderer::render(const core::vision::RenderScene& scene,
                               core::vision::RenderedFrame& out) {
  const int w = scene.camera.width_px;
  const int h = scene.camera.height_px;
  const cv::Matx33d k(scene.camera.fx_px, 0.0, scene.camera.cx_px, 0.0, scene.camera.fy_px,
                      scene.camera.cy_px, 0.0, 0.0, 1.0);
  const cv::Matx33d kinv = k.inv();
  out.colour.create(h, w, CV_8UC3);
  out.colour.setTo(cv::Scalar(128, 128, 128));
  out.id.create(h, w, CV_16UC1);
  out.id.setTo(0);
  inv_depth_.create(h, w, CV_32FC1);

  // Background n·X = d: 1/Z = (n·K⁻¹[u v 1]) / d, affine in (u, v); beyond 20 m (or behind)
  // it reads 20 m, as RgbdRenderer's.
  {
    const cv::Vec3d a = kinv.t() * scene.background_normal;
    const double d = scene.background_d;
    const double far = 1.0 / kFarM;
    for (int v = 0; v < h; ++v) {
      auto* row = inv_depth_.ptr<float>(v);
      const double step = std::abs(d) > 1e-12 ? a[0] / d : 0.0;
      double iz = std::abs(d) > 1e-12 ? (a[1] * v + a[2]) / d : 0.0;
      for (int u = 0; u < w; ++u, iz += step) {
        row[u] = static_cast<float>(iz > far ? iz : far);
      }
    }
  }

  for (const auto& p : scene.planes) {
    if (p.texture.empty() || !(p.width_m > 0.0) || !(p.height_m > 0.0)) {
      continue;
    }
    const cv::Matx33d hp = core::vision::RgbdRenderer::plane_homography(k, p);
    const cv::Matx33d hinv = hp.inv();
    const cv::Vec3d n(p.r(0, 2), p.r(1, 2), p.r(2, 2));
    const double c = n.dot(p.t_m);
    if (std::abs(c) < 1e-12) {
      continue;  // seen edge-on through the optical centre
    }
    const cv::Vec3d a = (kinv.t() * n) * (1.0 / c);  // 1/Z = a·[u v 1]
    const double tw = p.texture.cols;
    const double th = p.texture.rows;
    const std::array<cv::Vec3d, 4> tc = {cv::Vec3d{-0.5, -0.5, 1}, cv::Vec3d{tw - 0.5, -0.5, 1},
                                         cv::Vec3d{tw - 0.5, th - 0.5, 1},
                                         cv::Vec3d{-0.5, th - 0.5, 1}};
    double x0 = 1e18;
    double y0 = 1e18;
    double x1 = -1e18;
    double y1 = -1e18;
    bool behind = false;
    for (const auto& q : tc) {
      const cv::Vec3d pi = hp * q;
      if (pi[2] <= 1e-9) {
        behind = true;
        break;
      }
      x0 = std::min(x0, pi[0] / pi[2]);
      y0 = std::min(y0, pi[1] / pi[2]);
      x1 = std::max(x1, pi[0] / pi[2]);
      y1 = std::max(y1, pi[1] / pi[2]);
    }
    if (behind) {
      x0 = 0;
      y0 = 0;
      x1 = w - 1;
      y1 = h - 1;
    }
    const int u0 = std::max(0, static_cast<int>(std::floor(std::max(x0, -1.0))));
    const int v0 = std::max(0, static_cast<int>(std::floor(std::max(y0, -1.0))));
    const int u1 = std::min(w - 1, static_cast<int>(std::ceil(std::min(x1, w + 1.0))));
    const int v1 = std::min(h - 1, static_cast<int>(std::ceil(std::min(y1, h + 1.0))));
    const auto id = static_cast<std::uint16_t>(p.id);
    for (int v = v0; v <= v1; ++v) {
      auto* drow = inv_depth_.ptr<float>(v);
      auto* crow = out.colour.ptr<unsigned char>(v);
      auto* irow = out.id.ptr<std::uint16_t>(v);
      double iz = a[0] * u0 + a[1] * v + a[2];
      double nx = hinv(0, 0) * u0 + hinv(0, 1) * v + hinv(0, 2);
      double ny = hinv(1, 0) * u0 + hinv(1, 1) * v + hinv(1, 2);
      double nw = hinv(2, 0) * u0 + hinv(2, 1) * v + hinv(2, 2);
      for (int u = u0; u <= u1;
           ++u, iz += a[0], nx += hinv(0, 0), ny += hinv(1, 0), nw += hinv(2, 0)) {
        // Nearer than the buffer (larger 1/Z) and in front of the camera.
        if (!(iz > 0.0) || iz <= static_cast<double>(drow[u])) {
          continue;
        }
        const double rw = 1.0 / nw;
        const double tx = nx * rw;
        const double ty = ny * rw;
        if (tx < -0.5 || ty < -0.5 || tx >= tw - 0.5 || ty >= th - 0.5) {
          continue;
        }
        drow[u] = static_cast<float>(iz);
        sample(p.texture, tx, ty, crow + 3 * u);
        irow[u] = id;
      }
    }
  }

  out.depth_true_m.create(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v) {
    const auto* src = inv_depth_.ptr<float>(v);
    auto* dst = out.depth_true_m.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      dst[u] = 1.0F / src[u];
    }
  }
  photometric(scene.photometric, out.colour);
  // The deterministic half of the depth model (its edge band, the range); the random half runs
  // in FastSensorNoise.
  core::vision::DepthModel depth = scene.depth;
  depth.noise = false;
  depth.dropout = 0.0;
  core::vision::apply_depth_model(depth, 0, out.depth_true_m, out.depth_mm);
}

void FastPlaneRenderer::photometric(const core::vision::PhotometricModel& m, cv::Mat& colour) {
  if (m.blur_sigma_px > 0.05) {
    cv::GaussianBlur(colour, blurred_, cv::Size(0, 0), m.blur_sigma_px);
    std::swap(blurred_, colour);
  }
  const int w = colour.cols;
  const int h = colour.rows;
  if (vignette_w_ != w || vignette_h_ != h || vignette_v_ != m.vignetting ||
      vignette_gain_ != m.gain) {
    vignette_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    const double cx = (w - 1) * 0.5;
    const double cy = (h - 1) * 0.5;
    const double r2max = cx * cx + cy * cy;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max;
        vignette_[static_cast<std::size_t>(y) * w + x] =
            static_cast<float>((1.0 - m.vignetting * r2) * m.gain);
      }
    }
    vignette_w_ = w;
    vignette_h_ = h;
    vignette_v_ = m.vignetting;
    vignette_gain_ = m.gain;
  }
  const auto bias = static_cast<float>(m.bias) + 0.5F;  // + 0.5: round to nearest
  for (int y = 0; y < h; ++y) {
    auto* row = colour.ptr<unsigned char>(y);
    const float* f = vignette_.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        const float v = static_cast<float>(row[3 * x + c]) * f[x] + bias;
        row[3 * x + c] = static_cast<unsigned char>(std::clamp(v, 0.0F, 255.0F));
      }
    }
  }
}

}  // namespace labmm::drivers::sim::world
