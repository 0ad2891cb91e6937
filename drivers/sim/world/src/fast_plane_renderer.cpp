#include "labmm/drivers/sim/world/fast_plane_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "plane_raster.hpp"

namespace labmm::drivers::sim::world {

namespace {

constexpr double kFarM = 20.0;  // RgbdRenderer's: no surface → 20 m

// Bilinear sample of an 8-bit texture at (x, y), pixel centres at integers, as RgbdRenderer's
// (clamped to the texture), rounded to 8 bits. The texture's layout is read once per plane.
struct Texture {
  const unsigned char* data;
  std::size_t step;
  int ch;
  double xmax;  // w − 1
  double ymax;
  int x0max;  // max(0, w − 2)
  int y0max;
  int w1;  // w − 1
  int h1;

  explicit Texture(const cv::Mat& t)
      : data(t.data),
        step(t.step),
        ch(t.channels()),
        xmax(t.cols - 1.0),
        ymax(t.rows - 1.0),
        x0max(std::max(0, t.cols - 2)),
        y0max(std::max(0, t.rows - 2)),
        w1(t.cols - 1),
        h1(t.rows - 1) {}

  void sample(double x, double y, unsigned char* out) const {
    x = std::clamp(x, 0.0, xmax);
    y = std::clamp(y, 0.0, ymax);
    const int x0 = std::min(static_cast<int>(x), x0max);
    const int y0 = std::min(static_cast<int>(y), y0max);
    const int x1 = std::min(x0 + 1, w1);
    const int y1 = std::min(y0 + 1, h1);
    // 8-bit fixed-point weights (as OpenCV's own bilinear warps use 5 bits): the result is
    // within 1 DN of the float interpolation.
    const int fx = static_cast<int>((x - x0) * 256.0 + 0.5);
    const int fy = static_cast<int>((y - y0) * 256.0 + 0.5);
    const int w00 = (256 - fx) * (256 - fy);
    const int w01 = fx * (256 - fy);
    const int w10 = (256 - fx) * fy;
    const int w11 = fx * fy;
    const unsigned char* r0 = data + static_cast<std::size_t>(y0) * step;
    const unsigned char* r1 = data + static_cast<std::size_t>(y1) * step;
    if (ch == 3) {
      const unsigned char* a = r0 + 3 * x0;
      const unsigned char* b = r0 + 3 * x1;
      const unsigned char* c = r1 + 3 * x0;
      const unsigned char* d = r1 + 3 * x1;
      for (int k = 0; k < 3; ++k) {
        out[k] = static_cast<unsigned char>(
            (a[k] * w00 + b[k] * w01 + c[k] * w10 + d[k] * w11 + 32768) >> 16);
      }
      return;
    }
    const auto g = static_cast<unsigned char>(
        (r0[x0] * w00 + r0[x1] * w01 + r1[x0] * w10 + r1[x1] * w11 + 32768) >> 16);
    out[0] = g;
    out[1] = g;
    out[2] = g;
  }
};

// RgbdRenderer's deterministic depth model (apply_depth_model without noise or dropout): no
// measurement beside a depth edge (the shadow band left of a nearer surface) or outside
// 0.1..10 m; otherwise the true depth rounded to the millimetre.
void depth_to_mm(int edge_band_px, const cv::Mat& depth_true_m, cv::Mat& depth_mm,
                 std::vector<unsigned char>& invalid) {
  const int w = depth_true_m.cols;
  const int h = depth_true_m.rows;
  depth_mm.create(h, w, CV_16UC1);
  invalid.resize(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    const auto* zr = depth_true_m.ptr<float>(y);
    auto* out = depth_mm.ptr<std::uint16_t>(y);
    std::fill(invalid.begin(), invalid.end(), 0);
    if (edge_band_px > 0) {
      for (int x = 0; x + 1 < w; ++x) {
        const float z0 = zr[x];
        const float z1 = zr[x + 1];
        const float jump = std::max(0.01F, 0.03F * std::min(z0, z1));
        if (std::abs(z0 - z1) > jump) {
          invalid[static_cast<std::size_t>(x)] = 1;
          invalid[static_cast<std::size_t>(x + 1)] = 1;
          if (z1 < z0) {
            for (int k = 1; k < edge_band_px && x - k >= 0; ++k) {
              invalid[static_cast<std::size_t>(x - k)] = 1;
            }
          }
        }
      }
    }
    for (int x = 0; x < w; ++x) {
      const double z = zr[x];
      out[x] = (invalid[static_cast<std::size_t>(x)] != 0 || !(z > 0.1) || z > 10.0)
                   ? std::uint16_t{0}
                   : static_cast<std::uint16_t>(z * 1000.0 + 0.5);  // z > 0: lround's result
    }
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
  mask_.create(h, w, CV_8UC1);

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
    PlaneRaster r;
    if (!r.setup(k, kinv, p, w, h)) {
      continue;
    }
    const auto id = static_cast<std::uint16_t>(p.id);
    const cv::Vec3d& a = r.a;
    // Pass 1: depth, id and a mask of the pixels this plane wins (no texture reads).
    cv::Mat mask = mask_(cv::Rect(r.ua, r.va, r.ub - r.ua + 1, r.vb - r.va + 1));
    mask.setTo(0);
    int wu0 = w;
    int wu1 = -1;
    int wv0 = h;
    int wv1 = -1;
    for (int v = r.va; v <= r.vb; ++v) {
      int us = 0;
      int ue = -1;
      if (!r.row(v, us, ue)) {
        continue;
      }
      auto* drow = inv_depth_.ptr<float>(v);
      auto* irow = out.id.ptr<std::uint16_t>(v);
      auto* mrow = mask_.ptr<unsigned char>(v);
      double iz = a[0] * us + a[1] * v + a[2];
      bool won = false;
      for (int u = us; u <= ue; ++u, iz += a[0]) {
        if (iz > static_cast<double>(drow[u])) {  // nearer than the buffer (larger 1/Z)
          drow[u] = static_cast<float>(iz);
          irow[u] = id;
          mrow[u] = 255;
          wu0 = std::min(wu0, u);
          wu1 = std::max(wu1, u);
          won = true;
        }
      }
      if (won) {
        wv0 = std::min(wv0, v);
        wv1 = std::max(wv1, v);
      }
    }
    if (wu1 < 0) {
      continue;
    }
    // Pass 2: the texture warped by OpenCV's vectorised bilinear warp over the won pixels' box,
    // copied through the mask. The inverse map sends the box's pixel (x, y) to the texture.
    const cv::Rect box(wu0, wv0, wu1 - wu0 + 1, wv1 - wv0 + 1);
    const cv::Matx33d shift(1.0, 0.0, wu0, 0.0, 1.0, wv0, 0.0, 0.0, 1.0);
    cv::warpPerspective(p.texture, warped_, cv::Mat(r.hinv * shift), box.size(),
                        cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
    if (warped_.channels() == 1) {
      cv::cvtColor(warped_, warped_, cv::COLOR_GRAY2BGR);
    }
    warped_.copyTo(out.colour(box), mask_(box));
  }

  cv::divide(1.0, inv_depth_, out.depth_true_m, CV_32F);  // vectorised 1/(1/Z)
  photometric(scene.photometric, out.colour);
  // The deterministic half of the depth model (its edge band, the range); the random half runs
  // in FastSensorNoise.
  depth_to_mm(scene.depth.edge_band_px, out.depth_true_m, out.depth_mm, invalid_);
}

void FastPlaneRenderer::photometric(const core::vision::PhotometricModel& m, cv::Mat& colour) {
  if (m.blur_sigma_px > 0.05) {
    cv::GaussianBlur(colour, blurred_, cv::Size(0, 0), m.blur_sigma_px);
    std::swap(blurred_, colour);
  }
  if (gain_in_post_) {
    return;
  }
  const int w = colour.cols;
  const int h = colour.rows;
  if (vignette_w_ != w || vignette_h_ != h || vignette_v_ != m.vignetting ||
      vignette_gain_ != m.gain) {
    vignette_.create(h, w, CV_32FC3);
    const double cx = (w - 1) * 0.5;
    const double cy = (h - 1) * 0.5;
    const double r2max = cx * cx + cy * cy;
    for (int y = 0; y < h; ++y) {
      auto* row = vignette_.ptr<cv::Vec3f>(y);
      for (int x = 0; x < w; ++x) {
        const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max;
        const auto f = static_cast<float>((1.0 - m.vignetting * r2) * m.gain);
        row[x] = {f, f, f};
      }
    }
    vignette_w_ = w;
    vignette_h_ = h;
    vignette_v_ = m.vignetting;
    vignette_gain_ = m.gain;
  }
  // colour × gain × (1 − v·r²) + bias, saturated and rounded by convertTo (vectorised).
  colour.convertTo(scratch_, CV_32FC3);
  cv::multiply(scratch_, vignette_, scratch_);
  scratch_.convertTo(colour, CV_8UC3, 1.0, m.bias);
}

}  // namespace labmm::drivers::sim::world
