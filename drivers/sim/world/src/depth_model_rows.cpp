#include "depth_model_rows.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>

namespace labmm::drivers::sim::world::raster {

namespace {

// 1/Z → Z, and the jumps between neighbours of a row: jump[x] = |Z(x) − Z(x+1)| over the
// threshold, near[x] = that the right-hand one is the nearer.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void depth_row(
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
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void depth_mm_row(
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

// A row's edge band from its jumps (RgbdRenderer's rule): both pixels of a jump, and left of a
// nearer right-hand surface the band's further pixels. As flags combined over whole rows (they
// vectorise; the jumps are rare, and a scan for them was branchy): invalid[x] = jump[x] |
// jump[x − 1] | (jump & nearer)[x + k] for k = 1 … band − 1. jump[w − 1] must be 0.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void edge_band_row(
    const unsigned char* __restrict jump, const unsigned char* __restrict nearer,
    unsigned char* __restrict invalid, int w, int band) {
  invalid[0] = jump[0];
  for (int x = 1; x < w; ++x) {
    invalid[x] = static_cast<unsigned char>(jump[x] | jump[x - 1]);
  }
  for (int k = 1; k < band; ++k) {
    for (int x = 0; x + k < w; ++x) {
      invalid[x] = static_cast<unsigned char>(invalid[x] | (jump[x + k] & nearer[x + k]));
    }
  }
}

}  // namespace

void depth_to_mm_row(int edge_band_px, const float* iz, float* z, std::uint16_t* mm,
                     unsigned char* scratch, int w) {
  unsigned char* jump = scratch;
  unsigned char* nearer = jump + w;
  unsigned char* invalid = nearer + w;
  depth_row(iz, z, jump, nearer, w);
  jump[w - 1] = 0;  // no right-hand neighbour
  if (edge_band_px > 0) {
    edge_band_row(jump, nearer, invalid, w, edge_band_px);
  } else {
    std::memset(invalid, 0, static_cast<std::size_t>(w));
  }
  depth_mm_row(z, invalid, mm, w);
}

}  // namespace labmm::drivers::sim::world::raster
