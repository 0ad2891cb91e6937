#pragma once
// RgbdRenderer's deterministic depth model for FastPlaneRenderer, one row at a time: 1/Z → Z,
// the edge band beside depth jumps (the shadow band left of a nearer surface), the 0.1–10 m range,
// the millimetres. Vectorised row kernels (AVX-512, AVX2, plain x86-64: the same bytes). Internal
// to drivers/sim/world.
#include <cstdint>

namespace labmm::drivers::sim::world::raster {

// One row from its 1/Z: the true depth z (m) and the measured millimetres mm (0: none).
// `scratch` holds 3·w bytes.
void depth_to_mm_row(int edge_band_px, const float* iz, float* z, std::uint16_t* mm,
                     unsigned char* scratch, int w);

}  // namespace labmm::drivers::sim::world::raster
