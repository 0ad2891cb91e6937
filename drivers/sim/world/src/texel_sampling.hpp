#pragma once
// Texture sampling for FastPlaneRenderer: a run's texel coordinates (8-bit fixed point) and the
// bilinear blend of its pixels from a packed texture level, plain and AVX2 (the same integer
// operations per channel, so the same bytes). Internal to drivers/sim/world.
#include <cstdint>

#include <opencv2/core.hpp>

#include "packed_texture.hpp"

namespace labmm::drivers::sim::world::raster {

// Bilinear blend of pixels [i0, n) of a run, B G R out (3 bytes per pixel).
void blend_scalar(const PackedTexture::Level& t, const std::int32_t* texel, const std::int32_t* fx,
                  const std::int32_t* fy, int i0, int n, unsigned char* out);

// The same blend of all n pixels, eight at a time; the texel arrays must hold 8 valid entries
// past n. Call only where the CPU has AVX2.
void blend_avx2(const PackedTexture::Level& t, const std::int32_t* texel, const std::int32_t* fx,
                const std::int32_t* fy, int n, unsigned char* out);

// Texels per pixel at image point (u, v) of a plane (image → texture map m).
double texels_per_pixel(const cv::Matx33d& m, double sg, double u, double v);

// A run's texel offsets and 8-bit weights from the homography's affine rows.
void texel_row(std::int32_t* texel, std::int32_t* fx, std::int32_t* fy, int n, double x0, double dx,
               double y0, double dy, double w0, double dw, int xmax_fx, int ymax_fx, int stride);

}  // namespace labmm::drivers::sim::world::raster
