#pragma once
// sin and cos of one angle, for FK and IK: Cody-Waite reduction by π/2 (fdlibm's three-part
// split, exact for |x| < 2^19) and Taylor polynomials to r^15 / r^16 on |r| ≤ π/4 (truncation
// below 5e-17). About 1 ulp; several times faster than glibc's sincos for the six joint angles of
// an FK, and the same on every standard library (determinism: no libm version in the results).
// Larger |x| fall back to std::sin / std::cos.
#include <cmath>
#include <cstdint>

namespace labmm::core::robot::detail {

inline void sin_cos(double x, double& s, double& c) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of π/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double kPio2_3 = 2.02226624871116645580e-21;  // next 33 bits
  constexpr double kRoundMagic = 6755399441055744.0;      // 1.5·2^52: adding it rounds to integer
  if (!(std::abs(x) < 5.0e5)) {                           // also NaN and ±inf
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  const double kf = (x * kTwoOverPi + kRoundMagic) - kRoundMagic;
  const double r = ((x - kf * kPio2_1) - kf * kPio2_2) - kf * kPio2_3;
  const double r2 = r * r;
  // sin r = r·(1 - r²/3! + r⁴/5! - …), cos r = 1 - r²/2! + r⁴/4! - …, Horner in r².
  const double ps =
      1.0 +
      r2 * (-1.0 / 6.0 +
            r2 * (1.0 / 120.0 +
                  r2 * (-1.0 / 5040.0 +
                        r2 * (1.0 / 362880.0 +
                              r2 * (-1.0 / 39916800.0 +
                                    r2 * (1.0 / 6227020800.0 + r2 * (-1.0 / 1307674368000.0)))))));
  const double pc =
      1.0 + r2 * (-0.5 + r2 * (1.0 / 24.0 +
                               r2 * (-1.0 / 720.0 +
                                     r2 * (1.0 / 40320.0 +
                                           r2 * (-1.0 / 3628800.0 +
                                                 r2 * (1.0 / 479001600.0 +
                                                       r2 * (-1.0 / 87178291200.0 +
                                                             r2 * (1.0 / 20922789888000.0))))))));
  const double sr = r * ps;
  const double cr = pc;
  switch (static_cast<std::int64_t>(kf) & 3) {
    case 0:
      s = sr;
      c = cr;
      break;
    case 1:
      s = cr;
      c = -sr;
      break;
    case 2:
      s = -sr;
      c = -cr;
      break;
    default:
      s = -cr;
      c = sr;
      break;
  }
}

}  // namespace labmm::core::robot::detail
