#include "labmm/core/vision/rgbd_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/planar_template.hpp"

namespace labmm::core::vision {

namespace {

constexpr float kFarM = 20.0F;

cv::Matx33d texture_to_plane(const TexturedPlane& p) {
  const double w = p.texture.cols;
  const double h = p.texture.rows;
  const double sx = p.width_m / w;
  const double sy = p.height_m / h;
  return {sx, 0.0, -(w - 1) * 0.5 * sx, 0.0, -sy, (h - 1) * 0.5 * sy, 0.0, 0.0, 1.0};
}

// Bilinear sample of an 8-bit 1- or 3-channel texture at (x, y), pixel centres at integers.
cv::Vec3f sample(const cv::Mat& tex, double x, double y) {
  const int w = tex.cols;
  const int h = tex.rows;
  x = std::clamp(x, 0.0, w - 1.0);
  y = std::clamp(y, 0.0, h - 1.0);
  const int x0 = std::min(static_cast<int>(x), w - 2 < 0 ? 0 : w - 2);
  const int y0 = std::min(static_cast<int>(y), h - 2 < 0 ? 0 : h - 2);
  const int x1 = std::min(x0 + 1, w - 1);
  const int y1 = std::min(y0 + 1, h - 1);
  const auto fx = static_cast<float>(x - x0);
  const auto fy = static_cast<float>(y - y0);
  if (tex.channels() == 3) {
    const auto& a = tex.at<cv::Vec3b>(y0, x0);
    const auto& b = tex.at<cv::Vec3b>(y0, x1);
    const auto& c = tex.at<cv::Vec3b>(y1, x0);
    const auto& d = tex.at<cv::Vec3b>(y1, x1);
    cv::Vec3f out;
    for (int k = 0; k < 3; ++k) {
      const float top = static_cast<float>(a[k]) + fx * static_cast<float>(b[k] - a[k]);
      const float bot = static_cast<float>(c[k]) + fx * static_cast<float>(d[k] - c[k]);
      out[k] = top + fy * (bot - top);
    }
    return out;
  }
  const float a = tex.at<unsigned char>(y0, x0);
  const float b = tex.at<unsigned char>(y0, x1);
  const float c = tex.at<unsigned char>(y1, x0);
  const float d = tex.at<unsigned char>(y1, x1);
  const float top = a + fx * (b - a);
  const float bot = c + fx * (d - c);
  const float v = top + fy * (bot - top);
  return {v, v, v};
}

}  // namespace

cv::Matx33d RgbdRenderer::plane_homography(const cv::Matx33d& k, const TexturedPlane& p) {
  const cv::Matx33d rt(p.r(0, 0), p.r(0, 1), p.t_m[0], p.r(1, 0), p.r(1, 1), p.t_m[1], p.r(2, 0),
                       p.r(2, 1), p.t_m[2]);
  return k * rt * texture_to_plane(p);
}

void RgbdRenderer::render(const RenderScene& scene, RenderedFrame& out) {
  const int s = scene.supersample;
  if (s < 1 || s % 2 == 0) {
    throw std::invalid_argument("RgbdRenderer: supersample must be odd (pixel centres on samples)");
  }
  const int w = scene.camera.width_px;
  const int h = scene.camera.height_px;
  const int ws = w * s;
  const int hs = h * s;
  // Supersampled camera: full-resolution continuous x ↔ super x_s = s·x + (s − 1)/2.
  const double off = (s - 1) * 0.5;
  const cv::Matx33d kss(scene.camera.fx_px * s, 0.0, scene.camera.cx_px * s + off, 0.0,
                        scene.camera.fy_px * s, scene.camera.cy_px * s + off, 0.0, 0.0, 1.0);
  const cv::Matx33d kinv = kss.inv();

  if (scene.background.empty()) {
    colour_ss_.create(hs, ws, CV_32FC3);
    colour_ss_.setTo(cv::Scalar(128, 128, 128));
  } else {
    cv::resize(scene.background, background_ss_, cv::Size(ws, hs), 0, 0, cv::INTER_LINEAR);
    if (background_ss_.channels() == 1) {
      cv::cvtColor(background_ss_, background_ss_, cv::COLOR_GRAY2BGR);
    }
    background_ss_.convertTo(colour_ss_, CV_32FC3);
  }
  depth_ss_.create(hs, ws, CV_32FC1);
  id_ss_.create(hs, ws, CV_16UC1);
  id_ss_.setTo(0);
  {
    const cv::Vec3d nb = scene.background_normal;
    // n·K⁻¹[u v 1] is affine in (u, v).
    const cv::Vec3d a = kinv.t() * nb;
    for (int v = 0; v < hs; ++v) {
      auto* row = depth_ss_.ptr<float>(v);
      for (int u = 0; u < ws; ++u) {
        const double den = a[0] * u + a[1] * v + a[2];
        const double z = std::abs(den) > 1e-12 ? scene.background_d / den : -1.0;
        row[u] = (z > 0.0 && z < static_cast<double>(kFarM)) ? static_cast<float>(z) : kFarM;
      }
    }
  }

  for (const auto& p : scene.planes) {
    if (p.texture.empty() || !(p.width_m > 0.0) || !(p.height_m > 0.0)) {
      continue;
    }
    const cv::Matx33d hp = plane_homography(kss, p);
    const cv::Matx33d hinv = hp.inv();
    const cv::Vec3d n(p.r(0, 2), p.r(1, 2), p.r(2, 2));
    const double c = n.dot(p.t_m);
    const cv::Vec3d a = kinv.t() * n;
    // Bounding box of the projected corners (the whole image when a corner is behind).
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
      x1 = ws - 1;
      y1 = hs - 1;
    }
    const int u0 = std::max(0, static_cast<int>(std::floor(x0)));
    const int v0 = std::max(0, static_cast<int>(std::floor(y0)));
    const int u1 = std::min(ws - 1, static_cast<int>(std::ceil(x1)));
    const int v1 = std::min(hs - 1, static_cast<int>(std::ceil(y1)));
    for (int v = v0; v <= v1; ++v) {
      auto* drow = depth_ss_.ptr<float>(v);
      auto* crow = colour_ss_.ptr<cv::Vec3f>(v);
      auto* irow = id_ss_.ptr<std::uint16_t>(v);
      for (int u = u0; u <= u1; ++u) {
        const double den = a[0] * u + a[1] * v + a[2];
        if (std::abs(den) < 1e-12) {
          continue;
        }
        const double z = c / den;
        if (!(z > 0.0) || z >= static_cast<double>(drow[u])) {
          continue;
        }
        const double hw = hinv(2, 0) * u + hinv(2, 1) * v + hinv(2, 2);
        const double tx = (hinv(0, 0) * u + hinv(0, 1) * v + hinv(0, 2)) / hw;
        const double ty = (hinv(1, 0) * u + hinv(1, 1) * v + hinv(1, 2)) / hw;
        if (tx < -0.5 || ty < -0.5 || tx >= tw - 0.5 || ty >= th - 0.5) {
          continue;
        }
        drow[u] = static_cast<float>(z);
        crow[u] = sample(p.texture, tx, ty);
        irow[u] = static_cast<std::uint16_t>(p.id);
      }
    }
  }

  // Box filter of s×s samples per pixel; depth and id at the pixel centre sample.
  cv::Mat colour_f;
  cv::resize(colour_ss_, colour_f, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  out.depth_true_m.create(h, w, CV_32FC1);
  out.id.create(h, w, CV_16UC1);
  const int c0 = (s - 1) / 2;
  for (int y = 0; y < h; ++y) {
    const auto* drow = depth_ss_.ptr<float>(y * s + c0);
    const auto* irow = id_ss_.ptr<std::uint16_t>(y * s + c0);
    auto* od = out.depth_true_m.ptr<float>(y);
    auto* oi = out.id.ptr<std::uint16_t>(y);
    for (int x = 0; x < w; ++x) {
      od[x] = drow[x * s + c0];
      oi[x] = irow[x * s + c0];
    }
  }
  apply_photometric(scene.photometric, scene.noise_seed, colour_f);
  colour_f.convertTo(out.colour, CV_8UC3);  // saturating, rounds to nearest
  if (scene.photometric.jpeg_quality > 0) {
    std::vector<unsigned char> buf;
    cv::imencode(".jpg", out.colour, buf,
                 {cv::IMWRITE_JPEG_QUALITY, scene.photometric.jpeg_quality});
    out.colour = cv::imdecode(buf, cv::IMREAD_COLOR);
  }
  apply_depth_model(scene.depth, scene.noise_seed ^ 0xA5A5A5A5ULL, out.depth_true_m, out.depth_mm);
}

}  // namespace labmm::core::vision
