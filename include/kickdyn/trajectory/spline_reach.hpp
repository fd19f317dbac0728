/// @file spline_reach.hpp
/// The exact farthest point of a clamped cubic B-spline from a centre (the kick leg's hip): the reach test of
/// Wenk & Röfer 2014, eq. (7), corrected (centre not at the origin, whole curve rather than one segment).
///
/// On each span the squared distance f(s) = ‖B(s) − c‖² is a degree-6 polynomial in the span parameter s ∈ [0, 1].
/// Its maximum is at an end or at a sign change of f′ (degree 5). Those are isolated without sampling: between two
/// consecutive sign changes of f″ the polynomial f′ is monotone, so it has at most one root there, found by
/// bisection-safeguarded Newton; the sign changes of f″ come the same way from f‴, and so on down to a line.
/// A span whose Bernstein coefficients of f (an upper bound, Farin 2002, convex-hull property) do not exceed the
/// best value found so far is skipped. Lengths in the spline's unit (m), times in s.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/trajectory/clamped_bspline.hpp"

namespace kickdyn {

namespace detail {

/// p(x) and p′(x) of c₀ + c₁x + … + c_degree·x^degree.
template <typename Scalar>
void evaluatePolynomial(const Scalar* coefficients, int degree, Scalar x, Scalar& value, Scalar& slope) noexcept {
  value = coefficients[degree];
  slope = Scalar(0);
  for (int k = degree - 1; k >= 0; --k) {
    slope = slope * x + value;
    value = value * x + coefficients[k];
  }
}

/// The root of a polynomial that is monotone on [a, b] with p(a), p(b) of strictly opposite signs.
template <typename Scalar>
Scalar bracketedRoot(const Scalar* coefficients, int degree, Scalar a, Scalar b, Scalar value_a) noexcept {
  using std::abs;
  const Scalar tolerance = Scalar(2) * Eigen::NumTraits<Scalar>::epsilon();
  const bool rising = value_a < Scalar(0);
  Scalar x = Scalar(0.5) * (a + b);
  for (int iteration = 0; iteration < 100; ++iteration) {
    Scalar value;
    Scalar slope;
    evaluatePolynomial(coefficients, degree, x, value, slope);
    if (value == Scalar(0)) {
      return x;
    }
    if ((value < Scalar(0)) == rising) {
      a = x;
    } else {
      b = x;
    }
    Scalar next = slope != Scalar(0) ? x - value / slope : a;
    if (!(next > a && next < b)) {
      next = Scalar(0.5) * (a + b);
    }
    if (abs(next - x) <= tolerance * (Scalar(1) + abs(x)) || b - a <= tolerance) {
      return next;
    }
    x = next;
  }
  return x;
}

/// Sign changes of a polynomial (degree ≤ 6) inside (0, 1), ascending; returns their number.
template <typename Scalar>
int signChangesInUnitInterval(const Scalar* coefficients, int degree, Scalar* roots) noexcept {
  while (degree > 0 && coefficients[degree] == Scalar(0)) {
    --degree;
  }
  if (degree <= 0) {
    return 0;
  }
  if (degree == 1) {
    const Scalar root = -coefficients[0] / coefficients[1];
    if (root > Scalar(0) && root < Scalar(1)) {
      roots[0] = root;
      return 1;
    }
    return 0;
  }
  Scalar derivative[6];
  for (int k = 0; k < degree; ++k) {
    derivative[k] = static_cast<Scalar>(k + 1) * coefficients[k + 1];
  }
  Scalar breaks[7];
  const int inner = signChangesInUnitInterval(derivative, degree - 1, breaks + 1);
  breaks[0] = Scalar(0);
  breaks[inner + 1] = Scalar(1);
  int count = 0;
  Scalar slope;
  Scalar value_a;
  evaluatePolynomial(coefficients, degree, breaks[0], value_a, slope);
  for (int k = 0; k <= inner; ++k) {
    Scalar value_b;
    evaluatePolynomial(coefficients, degree, breaks[k + 1], value_b, slope);
    if ((value_a < Scalar(0) && value_b > Scalar(0)) || (value_a > Scalar(0) && value_b < Scalar(0))) {
      roots[count++] = bracketedRoot(coefficients, degree, breaks[k], breaks[k + 1], value_a);
    }
    value_a = value_b;
  }
  return count;
}

}  // namespace detail

/// Where a spline is farthest from a point: the squared distance, the time and the span.
template <typename Scalar>
struct FarthestPoint {
  Scalar squared_distance = Scalar(0);
  Scalar time = Scalar(0);
  Eigen::Index span = 0;
};

/// The exact maximum of ‖B(t) − centre‖² over t ∈ [t0, tn] (Wenk & Röfer 2014, eq. (7), corrected).
template <typename Scalar, int Dim, int NumPoints, typename Derived>
FarthestPoint<Scalar> farthestPoint(const ClampedCubicBSpline<Scalar, Dim, NumPoints>& spline,
                                    const Eigen::MatrixBase<Derived>& centre) noexcept {
  using Point = Eigen::Matrix<Scalar, Dim, 1>;
  // Bernstein-from-power weights C(i, j)/C(6, j) for the degree-6 upper bound.
  static constexpr double kBinomial6[7] = {1, 6, 15, 20, 15, 6, 1};
  FarthestPoint<Scalar> best;
  best.time = spline.startTime();
  best.squared_distance = (spline.position(spline.startTime()) - centre).squaredNorm();
  const Eigen::Index spans = spline.spanCount();
  const auto& times = spline.times();
  for (Eigen::Index i = 0; i < spans; ++i) {
    const auto e = spline.spanPolynomial(i);
    const Point end_point = e.col(0) + e.col(1) + e.col(2) + e.col(3);
    const Scalar end_value = (end_point - centre).squaredNorm();
    if (end_value > best.squared_distance) {
      best = {end_value, times(i + 1), i};
    }
    Point q[4] = {e.col(0) - centre, e.col(1), e.col(2), e.col(3)};
    Scalar f[7];
    for (int m = 0; m <= 6; ++m) {
      f[m] = Scalar(0);
      for (int a = (m > 3 ? m - 3 : 0); a <= (m < 3 ? m : 3); ++a) {
        f[m] += q[a].dot(q[m - a]);
      }
    }
    Scalar bound = f[0];
    for (int k = 1; k <= 6; ++k) {
      Scalar bernstein(0);
      Scalar binomial_ik(1);
      for (int j = 0; j <= k; ++j) {
        bernstein += binomial_ik / static_cast<Scalar>(kBinomial6[j]) * f[j];
        binomial_ik = binomial_ik * static_cast<Scalar>(k - j) / static_cast<Scalar>(j + 1);
      }
      bound = bernstein > bound ? bernstein : bound;
    }
    if (!(bound > best.squared_distance)) {
      continue;
    }
    Scalar slope_coefficients[6];
    for (int k = 0; k < 6; ++k) {
      slope_coefficients[k] = static_cast<Scalar>(k + 1) * f[k + 1];
    }
    Scalar critical[6];
    const int count = detail::signChangesInUnitInterval(slope_coefficients, 5, critical);
    for (int k = 0; k < count; ++k) {
      Scalar value;
      Scalar slope;
      detail::evaluatePolynomial(f, 6, critical[k], value, slope);
      if (value > best.squared_distance) {
        best = {value, times(i) + critical[k] * (times(i + 1) - times(i)), i};
      }
    }
  }
  return best;
}

}  // namespace kickdyn
