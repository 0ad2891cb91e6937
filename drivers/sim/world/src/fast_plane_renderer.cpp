#include "labmm/drivers/sim/world/fast_plane_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

// GCC 12 warns that the AVX-512 intrinsics' own undefined pass-through values may be used
// uninitialised (they are masked off).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#include <opencv2/imgproc.hpp>

#include "depth_model_rows.hpp"
#include "depth_test_rows.hpp"
#include "packed_texture.hpp"
#include "plane_raster.hpp"
#include "row_blur.hpp"
#include "texel_sampling.hpp"

namespace labmm::drivers::sim::world {

namespace {

constexpr double kFarM = 20.0;  // RgbdRenderer's: no surface → 20 m
constexpr std::size_t kMaxCachedTextures = 64;
// Texels per pixel beyond which a plane is sampled from a pre-shrunk level (see slot_for).
constexpr double kShrinkAbove = 4.0;

// The end of the run of orow[u]'s owner from u (the first pixel with another owner, or w):
// sixteen owners per compare.
__attribute__((target("avx2"))) int run_end_avx2(const std::uint16_t* orow, int u, int w) {
  const std::uint16_t s = orow[u];
  const __m256i key = _mm256_set1_epi16(static_cast<short>(s));
  int e = u + 1;
  for (; e + 16 <= w; e += 16) {
    const __m256i o = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(orow + e));
    const auto same = static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi16(o, key)));
    if (same != 0xFFFFFFFFU) {
      return e + __builtin_ctz(~same) / 2;
    }
  }
  while (e < w && orow[e] == s) {
    ++e;
  }
  return e;
}

int run_end(const std::uint16_t* orow, int u, int w) {
  static const bool kAvx2 = __builtin_cpu_supports("avx2") != 0;
  if (kAvx2) {
    return run_end_avx2(orow, u, w);
  }
  const std::uint16_t s = orow[u];
  int e = u + 1;
  while (e < w && orow[e] == s) {
    ++e;
  }
  return e;
}

__attribute__((target_clones("avx2", "default"))) void fill_ids(std::uint16_t* __restrict ids,
                                                                int n, std::uint16_t id) {
  for (int i = 0; i < n; ++i) {
    ids[i] = id;
  }
}

// A row's gain × (1 − v·r²) per value (B, G, R alike), r² = ((x − cx)² + dy²) / r²max.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void vignette_row(
    float* __restrict f3, int w, double cx, double dy2, double r2max, double v, double gain) {
  for (int x = 0; x < w; ++x) {
    const double r2 = ((x - cx) * (x - cx) + dy2) / r2max;
    const auto f = static_cast<float>((1.0 - v * r2) * gain);
    f3[3 * x] = f;
    f3[3 * x + 1] = f;
    f3[3 * x + 2] = f;
  }
}

// In place: saturate(round_half_even(float(value) · f + bias)) (convertTo's cvRound and
// saturation).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void gain_row(
    unsigned char* __restrict row, const float* __restrict f, float bias, int n) {
  for (int i = 0; i < n; ++i) {
    const float q = static_cast<float>(row[i]) * f[i] + bias;
    const auto r = static_cast<int>(std::nearbyint(q));
    row[i] = static_cast<unsigned char>(r < 0 ? 0 : (r > 255 ? 255 : r));
  }
}

}  // namespace

const PackedTexture* FastPlaneRenderer::packed(const cv::Mat& texture) {
  for (const auto& t : textures_) {
    if (t->is(texture)) {
      return t.get();
    }
  }
  if (textures_.size() >= kMaxCachedTextures) {
    textures_.clear();  // a caller that keeps swapping textures: start again (never the cell)
  }
  textures_.push_back(std::make_shared<const PackedTexture>(texture));
  return textures_.back().get();
}

FastPlaneRenderer::Slot FastPlaneRenderer::slot_for(const PlaneRaster& r, const PackedTexture* t,
                                                    std::uint16_t id) {
  // The plane's smallest texel-to-pixel ratio over its box (the corners and the centre in front
  // of the camera) picks one level for the whole plane (no seams): the full texture up to
  // kShrinkAbove texels per pixel, then the level that keeps ≥ kShrinkAbove / 2 everywhere.
  // Why not shrink from 2: RgbdRenderer point-samples the full texture, and so did the camera
  // the perception figures were measured on; with the cover (~2.4 texels per pixel from the
  // start pose) area-averaged at level 1, the campaign's pose error rose (12 trials, seed 3:
  // mean 0.224 → 0.242 mm, p95 0.32 → 0.38 mm), at a CPU saving within the run-to-run noise.
  double rho = std::numeric_limits<double>::infinity();
  const double um = 0.5 * (r.ua + r.ub);
  const double vm = 0.5 * (r.va + r.vb);
  for (const auto& [u, v] : {std::pair{double(r.ua), double(r.va)},
                             {double(r.ub), double(r.va)},
                             {double(r.ua), double(r.vb)},
                             {double(r.ub), double(r.vb)},
                             {um, vm}}) {
    rho = std::min(rho, raster::texels_per_pixel(r.hinv, r.sg, u, v));
  }
  int level = 0;
  while (level + 1 < static_cast<int>(t->levels.size()) && rho >= kShrinkAbove) {
    rho *= 0.5;
    ++level;
  }
  const PackedTexture::Level& base = t->levels.front();
  const PackedTexture::Level& l = t->levels[static_cast<std::size_t>(level)];
  // Texel centres at integers on every level: x_l = (x₀ + ½)·s − ½, s = cols_l / cols₀.
  const double sx = static_cast<double>(l.cols) / base.cols;
  const double sy = static_cast<double>(l.rows) / base.rows;
  const cv::Matx33d shrink(sx, 0.0, 0.5 * sx - 0.5, 0.0, sy, 0.5 * sy - 0.5, 0.0, 0.0, 1.0);
  return {shrink * r.hinv, t, level, id};
}

void FastPlaneRenderer::sample_run(const Slot& s, int v, int u0, int n, unsigned char* out) {
  const PackedTexture::Level& t = s.texture->levels[static_cast<std::size_t>(s.level)];
  const cv::Matx33d& m = s.hinv;
  raster::texel_row(texel_.data(), fx_.data(), fy_.data(), n, m(0, 0) * u0 + m(0, 1) * v + m(0, 2),
                    m(0, 0), m(1, 0) * u0 + m(1, 1) * v + m(1, 2), m(1, 0),
                    m(2, 0) * u0 + m(2, 1) * v + m(2, 2), m(2, 0), (t.cols - 1) * 256,
                    (t.rows - 1) * 256, t.stride);
  static const bool kAvx2 = __builtin_cpu_supports("avx2") != 0;
  if (kAvx2 && vector_blend_) {
    // The vector blend's last step reads up to 8 entries past n: the run's last texel again.
    for (int i = n; i < n + 8; ++i) {
      texel_[static_cast<std::size_t>(i)] = texel_[static_cast<std::size_t>(n - 1)];
      fx_[static_cast<std::size_t>(i)] = fx_[static_cast<std::size_t>(n - 1)];
      fy_[static_cast<std::size_t>(i)] = fy_[static_cast<std::size_t>(n - 1)];
    }
    raster::blend_avx2(t, texel_.data(), fx_.data(), fy_.data(), n, out);
  } else {
    raster::blend_scalar(t, texel_.data(), fx_.data(), fy_.data(), 0, n, out);
  }
}

FastPlaneRenderer::FastPlaneRenderer() = default;
FastPlaneRenderer::~FastPlaneRenderer() = default;
FastPlaneRenderer::FastPlaneRenderer(FastPlaneRenderer&&) noexcept = default;
FastPlaneRenderer& FastPlaneRenderer::operator=(FastPlaneRenderer&&) noexcept = default;

void FastPlaneRenderer::render(const core::vision::RenderScene& scene,
                               core::vision::RenderedFrame& out) {
  const int w = scene.camera.width_px;
  const int h = scene.camera.height_px;
  const cv::Matx33d k(scene.camera.fx_px, 0.0, scene.camera.cx_px, 0.0, scene.camera.fy_px,
                      scene.camera.cy_px, 0.0, 0.0, 1.0);
  const cv::Matx33d kinv = k.inv();
  out.colour.create(h, w, CV_8UC3);
  out.id.create(h, w, CV_16UC1);
  out.depth_true_m.create(h, w, CV_32FC1);
  out.depth_mm.create(h, w, CV_16UC1);
  const auto wz = static_cast<std::size_t>(w);
  inv_depth_.resize(wz);
  owner_.resize(wz);
  texel_.resize(wz + 8);
  fx_.resize(wz + 8);
  fy_.resize(wz + 8);
  invalid_.resize(3 * wz);
  slots_.resize(scene.planes.size());
  if (scene.planes.size() >= 0xFFFFU) {
    throw std::invalid_argument("FastPlaneRenderer: more than 65534 planes");
  }

  // Each plane's raster set-up once; the planes that draw nothing are left out.
  rasters_.clear();
  drawn_.clear();
  for (std::size_t i = 0; i < scene.planes.size(); ++i) {
    const core::vision::TexturedPlane& p = scene.planes[i];
    PlaneRaster r;
    if (!r.setup(k, kinv, p, w, h)) {
      continue;
    }
    slots_[i] = slot_for(r, packed(p.texture), static_cast<std::uint16_t>(p.id));
    rasters_.push_back(r);
    drawn_.push_back(static_cast<std::uint16_t>(i + 1));
  }

  // Background n·X = d: 1/Z = (n·K⁻¹[u v 1]) / d, affine in (u, v); beyond 20 m (or behind)
  // it reads 20 m, as RgbdRenderer's.
  const cv::Vec3d bg = kinv.t() * scene.background_normal;
  const double bg_d = scene.background_d;
  const bool bg_seen = std::abs(bg_d) > 1e-12;
  const bool blur = scene.photometric.blur_sigma_px > 0.05;
  if (blur && !blur_) {
    blur_ = std::make_unique<RowBlur>();
  }
  const bool row_blur = blur && blur_->configure(scene.photometric.blur_sigma_px, w, h);

  // Row by row, every pass while the row is in the cache: the z-test of every plane (in the
  // scene's order: ties go to the earlier plane), then the owner runs (id, texels or the
  // background's grey), the blur's horizontal half (and the vertical half of the row its radius
  // above), the depth model.
  float* iz = inv_depth_.data();
  std::uint16_t* orow = owner_.data();
  for (int v = 0; v < h; ++v) {
    raster::background_row(iz, 0, w - 1, bg_seen ? (bg[1] * v + bg[2]) / bg_d : 0.0,
                           bg_seen ? bg[0] / bg_d : 0.0, 1.0 / kFarM);
    std::memset(orow, 0, wz * sizeof(std::uint16_t));
    for (std::size_t j = 0; j < rasters_.size(); ++j) {
      const PlaneRaster& r = rasters_[j];
      int us = 0;
      int ue = -1;
      if (v >= r.va && v <= r.vb && r.row(v, us, ue)) {
        raster::ztest_row(iz, orow, us, ue, r.row_inv_depth(v), r.a[0], drawn_[j], vector_blend_);
      }
    }
    auto* irow = out.id.ptr<std::uint16_t>(v);
    unsigned char* crow = out.colour.ptr<unsigned char>(v);
    int u = 0;
    while (u < w) {
      const std::uint16_t s = orow[u];
      const int e = run_end(orow, u, w);
      if (s == 0) {
        fill_ids(irow + u, e - u, 0);
        std::memset(crow + 3 * static_cast<std::ptrdiff_t>(u), 128,
                    3 * static_cast<std::size_t>(e - u));
      } else {
        const Slot& slot = slots_[s - 1U];
        fill_ids(irow + u, e - u, slot.id);
        sample_run(slot, v, u, e - u, crow + 3 * static_cast<std::ptrdiff_t>(u));
      }
      u = e;
    }
    if (row_blur) {
      blur_->push(out.colour, v);
    }
    // The deterministic half of the depth model (its edge band, the range); the random half
    // runs in FastSensorNoise.
    raster::depth_to_mm_row(scene.depth.edge_band_px, iz, out.depth_true_m.ptr<float>(v),
                            out.depth_mm.ptr<std::uint16_t>(v), invalid_.data(), w);
  }
  if (row_blur) {
    blur_->finish(out.colour);
  }
  photometric(scene.photometric, !row_blur && blur, out.colour);
}

void FastPlaneRenderer::photometric(const core::vision::PhotometricModel& m, bool blur,
                                    cv::Mat& colour) {
  if (blur) {
    cv::GaussianBlur(colour, blurred_, cv::Size(0, 0), m.blur_sigma_px);
    std::swap(blurred_, colour);
  }
  if (gain_in_post_) {
    return;
  }
  // colour × gain × (1 − v·r²) + bias, rounded to nearest (even) and saturated: the bytes of the
  // OpenCV chain this replaces (convertTo to float, multiply by a CV_32FC3 factor image,
  // convertTo with the bias), in one pass, the factor row computed on the fly (the same double
  // expression, then float) instead of streaming a 3.7 MB factor image.
  const int w = colour.cols;
  const int h = colour.rows;
  vignette_row_.resize(3 * static_cast<std::size_t>(w));
  const double cx = (w - 1) * 0.5;
  const double cy = (h - 1) * 0.5;
  const double r2max = cx * cx + cy * cy;
  const auto bias = static_cast<float>(m.bias);
  for (int y = 0; y < h; ++y) {
    vignette_row(vignette_row_.data(), w, cx, (y - cy) * (y - cy), r2max, m.vignetting, m.gain);
    unsigned char* row = colour.ptr<unsigned char>(y);
    gain_row(row, vignette_row_.data(), bias, 3 * w);
  }
}

}  // namespace labmm::drivers::sim::world
