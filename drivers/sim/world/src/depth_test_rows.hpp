#pragma once
// The z-test's row kernels, shared by FastPlaneRenderer (which draws the winners) and
// VisibilityTruth (which counts them), so that both win the same pixels bit for bit. Built for
// AVX-512, AVX2 and plain x86-64 (picked at load time); with no FMA contraction and the same
// operations lane by lane every path gives the same bytes. Each value is computed from its column
// directly (1/Z = c + a0·u in double, not a running sum), so the loops have no serial dependency.
// Internal to drivers/sim/world.
#include <cstdint>

namespace labmm::drivers::sim::world::raster {

// The background's 1/Z over [us, ue] of a row: 20 m (1/far) where it is farther or behind the
// camera.
void background_row(float* row, int us, int ue, double c, double a0, double far);

// The z-test of one plane over [us, ue] of a row: where its 1/Z is larger (nearer) than the
// row's, it takes the pixel (its 1/Z and `slot` in the owner row); ties stay with what was there.
// `vector` off: the plain code (for the tests that all paths win the same pixels).
void ztest_row(float* drow, std::uint16_t* orow, int us, int ue, double c, double a0,
               std::uint16_t slot, bool vector);

}  // namespace labmm::drivers::sim::world::raster
