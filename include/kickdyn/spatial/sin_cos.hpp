/// @file sin_cos.hpp
/// sin and cos of one angle together, as the joint rotations need them: a branch-light double version that is
/// several times faster than the C library's, and std::sin/std::cos for every other scalar (float, AutoDiffScalar).
///
/// Double: Cody-Waite reduction by π/2 (π/2 split into a 33-bit head, exact in k·head for |k| < 2^20, and a tail),
/// then the Taylor polynomials of sin (to x¹⁵) and cos (to x¹⁶) on [−π/4, π/4], whose truncation errors (< 7e-17
/// and < 3e-18) lie below half an ulp. Angles beyond ±1e5 rad fall back to the C library.
#pragma once

#include "kickdyn/config.hpp"

#include <cmath>

namespace kickdyn {

/// s = sin(angle), c = cos(angle) for any scalar with ADL-visible sin and cos.
template <typename Scalar>
EIGEN_ALWAYS_INLINE void sinCos(const Scalar& angle, Scalar& s, Scalar& c) {
  using std::cos;
  using std::sin;
  s = sin(angle);
  c = cos(angle);
}

/// Double precision: |error| within about one ulp of the correctly rounded values for |angle| ≤ 1e5 rad.
// Cody & Waite 1980 (argument reduction); Taylor series of sin and cos
EIGEN_ALWAYS_INLINE void sinCos(const double& angle, double& s, double& c) {
  if (!(std::abs(angle) <= 1e5)) {
    s = std::sin(angle);
    c = std::cos(angle);
    return;
  }
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kHalfPiHead = 1.5707963267341256;      // π/2 to 33 significant bits
  constexpr double kHalfPiTail = 6.0771005065061922e-11;  // π/2 − kHalfPiHead
  // Round to nearest by truncation (inline on SSE2, unlike nearbyint; safe under -ffast-math, unlike magic numbers).
  const double scaled = angle * kTwoOverPi;
  const long quadrant_count = static_cast<long>(scaled + (scaled >= 0.0 ? 0.5 : -0.5));
  const auto k = static_cast<double>(quadrant_count);
  const double x = (angle - k * kHalfPiHead) - k * kHalfPiTail;
  const double x2 = x * x;
  // Horner in x² with the coefficients ±1/n!.
  const double sin_x =
      x + x * x2 *
              (-1.0 / 6 +
               x2 * (1.0 / 120 +
                     x2 * (-1.0 / 5040 +
                           x2 * (1.0 / 362880 +
                                 x2 * (-1.0 / 39916800 +
                                       x2 * (1.0 / 6227020800 + x2 * (-1.0 / 1307674368000)))))));
  const double cos_x =
      1.0 + x2 * (-0.5 +
                  x2 * (1.0 / 24 +
                        x2 * (-1.0 / 720 +
                              x2 * (1.0 / 40320 +
                                    x2 * (-1.0 / 3628800 +
                                          x2 * (1.0 / 479001600 +
                                                x2 * (-1.0 / 87178291200 + x2 * (1.0 / 20922789888000))))))));
  const long quadrant = quadrant_count & 3;
  const double sin_sign = (quadrant & 2) != 0 ? -1.0 : 1.0;
  const double cos_sign = ((quadrant + 1) & 2) != 0 ? -1.0 : 1.0;
  const bool swap = (quadrant & 1) != 0;
  s = sin_sign * (swap ? cos_x : sin_x);
  c = cos_sign * (swap ? sin_x : cos_x);
}

}  // namespace kickdyn
