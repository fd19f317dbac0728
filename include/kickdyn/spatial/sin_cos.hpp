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
#include <cstddef>
#include <utility>

namespace kickdyn {

/// s = sin(angle), c = cos(angle) for any scalar with ADL-visible sin and cos.
template <typename Scalar>
EIGEN_ALWAYS_INLINE void sinCos(const Scalar& angle, Scalar& s, Scalar& c) {
  using std::cos;
  using std::sin;
  s = sin(angle);
  c = cos(angle);
}

namespace detail {

/// The Taylor coefficients of P and Q in sin x = x + x·x²·P(x²) and cos x = 1 + x²·Q(x²), highest power first,
/// {sin, cos} in each row: ±1/(2k+1)! and ±1/(2k)!, with a leading 0 so that both chains have the same length.
inline constexpr std::size_t kSinCosTerms = 8;
inline constexpr double kSinCosTaylor[kSinCosTerms][2] = {
    {0.0, 1.0 / 20922789888000},          {-1.0 / 1307674368000, -1.0 / 87178291200},
    {1.0 / 6227020800, 1.0 / 479001600}, {-1.0 / 39916800, -1.0 / 3628800},
    {1.0 / 362880, 1.0 / 40320},         {-1.0 / 5040, -1.0 / 720},
    {1.0 / 120, 1.0 / 24},               {-1.0 / 6, -0.5}};

/// P(x²) and Q(x²) by Horner's rule in the two lanes, unrolled at compile time.
template <typename Lanes, std::size_t... Term>
EIGEN_ALWAYS_INLINE Lanes sinCosHorner(const Lanes& x2, std::index_sequence<Term...>) {
  Lanes horner{kSinCosTaylor[0][0], kSinCosTaylor[0][1]};
  ((horner = horner * x2 + Lanes{kSinCosTaylor[Term + 1][0], kSinCosTaylor[Term + 1][1]}), ...);
  return horner;
}

}  // namespace detail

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
  // Both Horner chains in x² at once, lane 0 for sin and lane 1 for cos, as one SSE2 packet: a GCC/Clang vector
  // type where available (its operators are always inline, unlike Eigen's expression assignments inside the large
  // flattened passes), else Eigen's Array2d.
#if defined(__GNUC__) || defined(__clang__)
  typedef double Lanes __attribute__((vector_size(16)));
#else
  using Lanes = Eigen::Array<double, 2, 1>;
#endif
  const Lanes horner = detail::sinCosHorner(Lanes{x2, x2}, std::make_index_sequence<detail::kSinCosTerms - 1>{});
  // sin x = x + x·x²·P(x²), cos x = 1 + x²·Q(x²).
  const Lanes series = Lanes{x, 1.0} + Lanes{x * x2, x2} * horner;
  const double sin_x = series[0];
  const double cos_x = series[1];
  // angle = x + k·π/2: quadrant k mod 4 swaps sin and cos (odd k) and sets their signs.
  static constexpr double kSinSign[4] = {1.0, 1.0, -1.0, -1.0};
  static constexpr double kCosSign[4] = {1.0, -1.0, -1.0, 1.0};
  const auto quadrant = static_cast<std::size_t>(quadrant_count & 3);
  const bool swap = (quadrant & 1) != 0;
  s = kSinSign[quadrant] * (swap ? cos_x : sin_x);
  c = kCosSign[quadrant] * (swap ? sin_x : cos_x);
}

}  // namespace kickdyn
