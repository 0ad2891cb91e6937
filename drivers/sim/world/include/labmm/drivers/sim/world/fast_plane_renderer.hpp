#pragma once
// The wrist camera's renderer: the same scene and the same pictures as core/vision's RgbdRenderer
// at supersample 1 (exact plane depths at pixel centres, bilinear texture samples, nearest plane
// wins), many times faster for the few large planes of the cell. Why it is faster: a plane's
// inverse depth 1/Z = a·u + b·v + c and its texture homography's numerators are affine in the
// pixel, so each row is filled with additions; the z-test runs on 1/Z for every plane first and
// records which plane owns each pixel, so each pixel's texel is fetched once, for the plane that
// shows there (no warp of hidden pixels, no masked copies, no clear under the planes). One row at
// a time: z-test, owner runs, texels, the blur's two halves (RowBlur, cv::GaussianBlur's bytes)
// and the depth model all run while the row is in the cache, so no 1/Z or owner image streams
// through memory. Colour stays 8-bit; gain, vignetting and bias in one pass (the bytes of the
// OpenCV float chain it replaced). No threads, no global state: the same scene gives the same
// bytes, on every path (AVX-512, AVX2, plain x86-64).
#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/render_scene.hpp"

namespace labmm::drivers::sim::world {

struct PackedTexture;
struct PlaneRaster;
class RowBlur;

class FastPlaneRenderer {
 public:
  FastPlaneRenderer();
  ~FastPlaneRenderer();
  FastPlaneRenderer(FastPlaneRenderer&&) noexcept;
  FastPlaneRenderer& operator=(FastPlaneRenderer&&) noexcept;
  FastPlaneRenderer(const FastPlaneRenderer&) = delete;
  FastPlaneRenderer& operator=(const FastPlaneRenderer&) = delete;

  // `scene` is in the camera frame (as RgbdRenderer::render's). Uses scene.photometric's blur,
  // gain, bias and vignetting (not its noise: FastSensorNoise adds that) and scene.depth's
  // edge band (not its noise). Buffers are reused when the sizes match; each texture is packed
  // for the sampler the first time it is seen (and kept while the renderer lives).
  void render(const core::vision::RenderScene& scene, core::vision::RenderedFrame& out);

  // On: render() stops after the blur and leaves gain, vignetting and bias to the caller's
  // post-process (FastSensorNoise folds them into its pass over the same pixels).
  void set_gain_in_post_process(bool on) { gain_in_post_ = on; }

  // Off: the texel blend and the z-test run the plain x86-64 code even where AVX2 or AVX-512
  // is there (for the test that all paths give the same bytes).
  void set_vector_blend(bool on) { vector_blend_ = on; }

 private:
  // What the colour pass needs of a plane that passed its raster set-up.
  struct Slot {
    cv::Matx33d hinv;  // image → the chosen level's texels
    const PackedTexture* texture = nullptr;
    int level = 0;  // of texture's pre-shrunk levels
    std::uint16_t id = 0;
  };

  // `blur`: the whole-image blur (when the row blur declined the σ).
  void photometric(const core::vision::PhotometricModel& m, bool blur, cv::Mat& colour);
  const PackedTexture* packed(const cv::Mat& texture);
  static Slot slot_for(const PlaneRaster& r, const PackedTexture* t, std::uint16_t id);
  void sample_run(const Slot& s, int v, int u0, int n, unsigned char* out);

  // The row being drawn: 1/Z of the nearest surface so far, and the plane index + 1 owning
  // each pixel (0: background).
  std::vector<float> inv_depth_;
  std::vector<std::uint16_t> owner_;
  std::vector<PlaneRaster> rasters_;  // the planes that draw something, in the scene's order
  std::vector<std::uint16_t> drawn_;  // their index + 1
  std::unique_ptr<RowBlur> blur_;
  std::vector<Slot> slots_;
  std::vector<std::shared_ptr<const PackedTexture>> textures_;
  std::vector<std::int32_t> texel_;  // a run's top-left texel offsets and 8-bit weights
  std::vector<std::int32_t> fx_;
  std::vector<std::int32_t> fy_;
  cv::Mat blurred_;
  std::vector<unsigned char> invalid_;  // a row's depth jumps and edge band
  std::vector<float> vignette_row_;     // a row's gain × (1 − v·r²) per value
  bool gain_in_post_ = false;
  bool vector_blend_ = true;
};

}  // namespace labmm::drivers::sim::world
