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

// The row kernels below are built for AVX2 and for plain x86-64 (picked at load time); with no
// FMA contraction and the same operations lane by lane both give the same bytes. Each value is
// computed from its column directly (c + a·u, not a running sum), so the loops have no serial
// dependency and vectorise; VisibilityTruth evaluates the same expression.

// The background's 1/Z along a row, 20 m where it is farther or behind the camera.
__attribute__((target_clones("avx2", "default"))) void background_row(float* __restrict row, int w,
                                                                      double c, double a0,
                                                                      double far) {
  for (int u = 0; u < w; ++u) {
    const double iz = c + a0 * u;
    row[u] = static_cast<float>(iz > far ? iz : far);
  }
}

// The z-test of one plane over [us, ue] of a row: where its 1/Z is larger (nearer) than the
// buffer's, it takes the pixel (1/Z, id, mask). True when it took any pixel. (GCC 12 does not
// vectorise it: the compare-selects over three element widths stay scalar.)
__attribute__((target_clones("avx2", "default"))) bool ztest_row(float* __restrict drow,
                                                                 std::uint16_t* __restrict irow,
                                                                 unsigned char* __restrict mrow,
                                                                 int us, int ue, double c,
                                                                 double a0, std::uint16_t id) {
  unsigned char any = 0;
  for (int u = us; u <= ue; ++u) {
    const double iz = c + a0 * u;
    const bool won = iz > static_cast<double>(drow[u]);
    drow[u] = won ? static_cast<float>(iz) : drow[u];
    irow[u] = won ? id : irow[u];
    mrow[u] = won ? static_cast<unsigned char>(255) : mrow[u];
    any |= static_cast<unsigned char>(won);
  }
  return any != 0;
}

// 1/Z → Z, and the jumps between neighbours of a row: jump[x] = |Z(x) − Z(x+1)| over the
// threshold, near[x] = that the right-hand one is the nearer.
__attribute__((target_clones("avx2", "default"))) void depth_row(
    const float* __restrict iz, float* __restrict z, unsigned char* __restrict jump,
    unsigned char* __restrict right_nearer, int w) {
  for (int x = 0; x < w; ++x) {
    z[x] = 1.0F / iz[x];
  }
  for (int x = 0; x + 1 < w; ++x) {
    const float z0 = z[x];
    const float z1 = z[x + 1];
    const float lo = z0 < z1 ? z0 : z1;
    const float t = 0.03F * lo;
    const float threshold = t > 0.01F ? t : 0.01F;
    const float diff = std::fabs(z0 - z1);
    jump[x] = static_cast<unsigned char>(diff > threshold);
    right_nearer[x] = static_cast<unsigned char>(z1 < z0);
  }
}

// RgbdRenderer's deterministic depth model (apply_depth_model without noise or dropout): no
// measurement beside a depth edge (the shadow band left of a nearer surface) or outside
// 0.1..10 m; otherwise the true depth rounded to the millimetre.
__attribute__((target_clones("avx2", "default"))) void depth_mm_row(
    const float* __restrict z, const unsigned char* __restrict invalid,
    std::uint16_t* __restrict out, int w) {
  for (int x = 0; x < w; ++x) {
    // Z ≤ 20 m (the background's far plane): the conversion cannot overflow. The range test on
    // the integer millimetres (100..10000), not on float Z: GCC does not vectorise a loop whose
    // float compares may trap (-ftrapping-math).
    const auto mm = static_cast<int>(z[x] * 1000.0F + 0.5F);
    const bool ok = (invalid[x] == 0) & (mm >= 100) & (mm <= 10000);
    out[x] = static_cast<std::uint16_t>(ok ? mm : 0);
  }
}

void depth_to_mm(int edge_band_px, const cv::Mat& inv_depth, cv::Mat& depth_true_m,
                 cv::Mat& depth_mm, std::vector<unsigned char>& scratch) {
  const int w = inv_depth.cols;
  const int h = inv_depth.rows;
  depth_true_m.create(h, w, CV_32FC1);
  depth_mm.create(h, w, CV_16UC1);
  scratch.resize(static_cast<std::size_t>(w) * 3);
  unsigned char* jump = scratch.data();
  unsigned char* nearer = jump + w;
  unsigned char* invalid = nearer + w;
  for (int y = 0; y < h; ++y) {
    auto* zr = depth_true_m.ptr<float>(y);
    depth_row(inv_depth.ptr<float>(y), zr, jump, nearer, w);
    std::fill(invalid, invalid + w, 0);
    if (edge_band_px > 0) {
      // Both pixels of a jump; left of a nearer right-hand surface, the band's further pixels.
      for (int x = 0; x + 1 < w; ++x) {
        if (jump[x] == 0) {
          continue;
        }
        invalid[x] = 1;
        invalid[x + 1] = 1;
        if (nearer[x] != 0) {
          for (int k = 1; k < edge_band_px && x - k >= 0; ++k) {
            invalid[x - k] = 1;
          }
        }
      }
    }
    depth_mm_row(zr, invalid, depth_mm.ptr<std::uint16_t>(y), w);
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
    const bool seen = std::abs(d) > 1e-12;
    for (int v = 0; v < h; ++v) {
      background_row(inv_depth_.ptr<float>(v), w, seen ? (a[1] * v + a[2]) / d : 0.0,
                     seen ? a[0] / d : 0.0, far);
    }
  }

  for (const auto& p : scene.planes) {
    PlaneRaster r;
    if (!r.setup(k, kinv, p, w, h)) {
      continue;
    }
    const auto id = static_cast<std::uint16_t>(p.id);
    const cv::Vec3d& a = r.a;  // 1/Z = a·[u v 1]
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
      auto* mrow = mask_.ptr<unsigned char>(v);
      if (!ztest_row(inv_depth_.ptr<float>(v), out.id.ptr<std::uint16_t>(v), mrow, us, ue,
                     r.row_inv_depth(v), a[0], id)) {
        continue;
      }
      // The row's first and last won pixels (the warp's box).
      int first = us;
      while (mrow[first] == 0) {
        ++first;
      }
      int last = ue;
      while (mrow[last] == 0) {
        --last;
      }
      wu0 = std::min(wu0, first);
      wu1 = std::max(wu1, last);
      wv0 = std::min(wv0, v);
      wv1 = std::max(wv1, v);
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

  photometric(scene.photometric, out.colour);
  // The deterministic half of the depth model (its edge band, the range); the random half runs
  // in FastSensorNoise.
  depth_to_mm(scene.depth.edge_band_px, inv_depth_, out.depth_true_m, out.depth_mm, invalid_);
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
