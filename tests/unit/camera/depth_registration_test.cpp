// DepthRegistration against analytic scenes: depth images ray-cast from planes in a depth
// camera with a RealSense D435-like calibration (another focal length and centre than the
// colour camera, 15 mm beside it, slightly turned), reprojected into the colour camera and
// compared with the depth the colour camera's own rays would measure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "labmm/drivers/camera/depth_registration.hpp"
#include "labmm/test/counting_allocator.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace cam = labmm::drivers::camera;
namespace rt = labmm::core::runtime;

constexpr double kUnit = 0.0001;  // 0.1 mm counts: the comparison is not limited by quantisation

// A plane n·X = d (n unit) in some frame.
struct Plane {
  Eigen::Vector3d n;
  double d;
};

// The depth (z) where the ray through pixel (u, v) meets the plane, 0 when it does not.
double cast(const rt::PinholeIntrinsics& k, double u, double v, const Plane& p) {
  const Eigen::Vector3d ray((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0);
  const double denom = p.n.dot(ray);
  if (std::abs(denom) < 1e-9) return 0.0;
  const double z = p.d / denom;
  return z > 0.0 ? z : 0.0;
}

Plane in_frame(const Plane& p, const Eigen::Isometry3d& frame_T_p) {
  // X_p = T^-1 X_f: n·(R^T (X_f - t)) = d  =>  (R n)·X_f = d + (R n)·t
  const Eigen::Vector3d n = frame_T_p.linear() * p.n;
  return {n, p.d + n.dot(frame_T_p.translation())};
}

cam::DepthRegistrationConfig d435_like() {
  cam::DepthRegistrationConfig c;
  c.depth_intrinsics = {386.0, 386.0, 321.5, 238.9};
  c.colour_intrinsics = {615.0, 615.0, 320.0, 240.0};
  c.colour_T_depth = Eigen::Translation3d(0.015, 0.0002, -0.0004) *
                     Eigen::AngleAxisd(0.006, Eigen::Vector3d(0.3, 1.0, -0.2).normalized());
  return c;
}

// Renders the plane (given in the colour frame) as the depth camera sees it.
std::vector<std::uint16_t> depth_image(const cam::DepthRegistrationConfig& c,
                                       const std::vector<Plane>& colour_planes) {
  std::vector<std::uint16_t> img(static_cast<std::size_t>(c.depth_width_px * c.depth_height_px));
  const Eigen::Isometry3d depth_T_colour = c.colour_T_depth.inverse();
  for (int v = 0; v < c.depth_height_px; ++v) {
    for (int u = 0; u < c.depth_width_px; ++u) {
      double z = 0.0;
      for (const Plane& p : colour_planes) {
        const double zi = cast(c.depth_intrinsics, u, v, in_frame(p, depth_T_colour));
        if (zi > 0.0 && (z == 0.0 || zi < z)) z = zi;
      }
      img[static_cast<std::size_t>(v * c.depth_width_px + u)] =
          static_cast<std::uint16_t>(std::lround(z / kUnit));
    }
  }
  return img;
}

rt::DepthView16 view(const cam::DepthRegistrationConfig& c, const std::vector<std::uint16_t>& i) {
  return {i.data(), c.depth_width_px, c.depth_height_px,
          static_cast<std::int32_t>(c.depth_width_px * sizeof(std::uint16_t)), kUnit};
}

TEST(DepthRegistration, EqualCamerasGiveTheImageBack) {
  cam::DepthRegistrationConfig c;
  c.depth_intrinsics = c.colour_intrinsics = {600.0, 600.0, 320.0, 240.0};
  const std::vector<Plane> scene{{Eigen::Vector3d(0.2, -0.3, 1.0).normalized(), 0.7}};
  const std::vector<std::uint16_t> in = depth_image(c, scene);
  cam::DepthRegistration reg(c);
  EXPECT_EQ(reg.register_depth(view(c, in), kUnit), in);
}

// Random tilted planes at random distances: every colour pixel the plane covers gets a depth
// within what the depth camera's sampling allows of the colour camera's own ray-cast (a colour
// pixel takes the depth of the depth pixel covering it, whose centre may lie half a depth pixel
// away in u and in v, plus the margin: that offset times the depth's gradient across the depth
// image, z^2 / d * n_x / fx and n_y / fy on the plane n.X = d), and none is a hole.
TEST(DepthRegistration, ATiltedPlaneLandsWhereTheColourCameraSeesIt) {
  std::uint64_t s = labmm::test::seed() * 0x9E3779B97F4A7C15ull + 7;
  const auto uniform = [&s](double lo, double hi) {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return lo + (hi - lo) * static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  const cam::DepthRegistrationConfig c = d435_like();
  cam::DepthRegistration reg(c);
  const int cases = static_cast<int>(labmm::test::case_count(6));
  double worst_mm = 0.0;
  for (int k = 0; k < cases; ++k) {
    const Eigen::Vector3d n =
        Eigen::Vector3d(uniform(-0.5, 0.5), uniform(-0.5, 0.5), 1.0).normalized();
    const Plane p{n, uniform(0.3, 1.2)};
    const std::vector<std::uint16_t> in = depth_image(c, {p});
    const std::vector<std::uint16_t>& out = reg.register_depth(view(c, in), kUnit);
    int holes = 0, compared = 0;
    // The interior, away from where the two fields of view differ.
    for (int v = 40; v < c.colour_height_px - 40; ++v) {
      for (int u = 40; u < c.colour_width_px - 40; ++u) {
        const double z = cast(c.colour_intrinsics, u, v, p);
        const std::uint16_t got = out[static_cast<std::size_t>(v * c.colour_width_px + u)];
        if (got == 0) {
          ++holes;
          continue;
        }
        ++compared;
        const double err_mm = std::abs(got * kUnit - z) * 1e3;
        const double gradient = z * z / p.d *
                                (std::abs(p.n.x()) / c.depth_intrinsics.fx_px +
                                 std::abs(p.n.y()) / c.depth_intrinsics.fy_px);
        // + two roundings to 0.1 mm counts (the depth image and the registered one).
        const double tol_mm = 1e3 * 0.6 * gradient + 0.1;
        worst_mm = std::max(worst_mm, err_mm / tol_mm);
        ASSERT_LT(err_mm, tol_mm) << "case " << k << " pixel " << u << "," << v;
      }
    }
    EXPECT_EQ(holes, 0) << "case " << k;
    EXPECT_GT(compared, 100000) << "case " << k;
  }
  std::printf("registered depth: worst error %.2f of the sampling bound over %d planes\n", worst_mm,
              cases);
}

// Without the reprojection (depth used as if it were the colour image) the same check fails:
// the test would see a registration that did nothing.
TEST(DepthRegistration, UsingUnregisteredDepthWouldBeWrongByMillimetres) {
  const cam::DepthRegistrationConfig c = d435_like();
  const Plane p{Eigen::Vector3d(0.3, 0.2, 1.0).normalized(), 0.6};
  const std::vector<std::uint16_t> in = depth_image(c, {p});
  double worst_mm = 0.0;
  for (int v = 40; v < 440; v += 7) {
    for (int u = 40; u < 600; u += 7) {
      const std::uint16_t raw = in[static_cast<std::size_t>(v * c.depth_width_px + u)];
      worst_mm =
          std::max(worst_mm, std::abs(raw * kUnit - cast(c.colour_intrinsics, u, v, p)) * 1e3);
    }
  }
  EXPECT_GT(worst_mm, 5.0);
}

TEST(DepthRegistration, TheNearerSurfaceHidesTheFarther) {
  const cam::DepthRegistrationConfig c = d435_like();
  // A wall at 1 m and, in front of it, a plane at 0.5 m seen only... everywhere nearer wins.
  const Plane wall{Eigen::Vector3d(0, 0, 1), 1.0};
  const Plane near{Eigen::Vector3d(0, 0, 1), 0.5};
  const std::vector<std::uint16_t> in = depth_image(c, {wall, near});
  cam::DepthRegistration reg(c);
  const std::vector<std::uint16_t>& out = reg.register_depth(view(c, in), kUnit);
  for (int v = 60; v < 420; v += 10) {
    for (int u = 60; u < 580; u += 10) {
      EXPECT_NEAR(out[static_cast<std::size_t>(v * c.colour_width_px + u)] * kUnit, 0.5, 1e-3);
    }
  }
}

TEST(DepthRegistration, MissingDepthStaysMissingAndNothingIsAllocated) {
  const cam::DepthRegistrationConfig c = d435_like();
  std::vector<std::uint16_t> in(static_cast<std::size_t>(c.depth_width_px * c.depth_height_px), 0);
  cam::DepthRegistration reg(c);
  const auto before = labmm::test::allocation_count();
  const std::vector<std::uint16_t>& out = reg.register_depth(view(c, in), kUnit);
  EXPECT_EQ(labmm::test::allocation_count(), before);
  for (std::uint16_t d : out) ASSERT_EQ(d, 0);
  rt::DepthView16 wrong = view(c, in);
  wrong.width = 320;  // another size than configured: nothing is read
  for (std::uint16_t d : reg.register_depth(wrong, kUnit)) ASSERT_EQ(d, 0);
}

}  // namespace
