/// @file spline_reach.hpp
/// The exact farthest point of a clamped cubic B-spline from a centre (the kick leg's hip): the reach test of
/// Wenk & Röfer 2014, eq. (7), corrected (centre not at the origin, whole curve rather than one segment).
///
/// On each span the squared distance f(s) = ‖B(s) − c‖² is a degree-6 polynomial in the span parameter s ∈ [0, 1].
/// Its maximum is at an end or at a sign change of f′ (degree 5). Those are isolated without sampling: between two
/// consecutive sign changes of f″ the polynomial f′ is monotone, so it has at most one root there, found by
/// bisection-safeguarded Newton; the sign changes of f″ come the same way from f‴, and so on down to a quadratic.
/// When the Bernstein coefficients of f′ change sign only once, that single root is solved for directly.
/// A span whose Bernstein coefficients of f (an upper bound, Farin 2002, convex-hull property) do not exceed the
/// best value found so far is skipped. Lengths in the spline's unit (m), times in s.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/trajectory/clamped_bspline.hpp"

#include <utility>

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
Scalar bracketedRoot(const Scalar* coefficients, int degree, Scalar a, Scalar b, Scalar value_a,
                     Scalar value_b) noexcept {
  using std::abs;
  const Scalar tolerance = Scalar(2) * Eigen::NumTraits<Scalar>::epsilon();
  const bool rising = value_a < Scalar(0);
  // Start at the regula-falsi point of the bracket (a monotone function: usually close to the root).
  Scalar x = a - value_a * (b - a) / (value_b - value_a);
  if (!(x > a && x < b)) {
    x = Scalar(0.5) * (a + b);
  }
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
    if (slope != Scalar(0)) {
      const Scalar step = value / slope;
      if (abs(step) <= tolerance * (Scalar(1) + abs(x))) {
        const Scalar root = x - step;
        return root < a ? a : (root > b ? b : root);
      }
    }
    Scalar next = slope != Scalar(0) ? x - value / slope : a;
    if (!(next > a && next < b)) {
      next = Scalar(0.5) * (a + b);
    }
    if (b - a <= tolerance * (Scalar(1) + abs(a))) {
      return next;
    }
    x = next;
  }
  return x;
}

/// Sign changes of a polynomial (degree ≤ 6) inside (0, 1), ascending; returns their number. With
/// `falling_only` just those from + to − (the maxima of the polynomial's antiderivative).
template <typename Scalar>
int signChangesInUnitInterval(const Scalar* coefficients, int degree, Scalar* roots,
                              bool falling_only = false) noexcept {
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
  if (degree == 2) {
    // Simple roots of c₂x² + c₁x + c₀ without cancellation (a double root is no sign change).
    using std::sqrt;
    const Scalar a = coefficients[2];
    const Scalar b = coefficients[1];
    const Scalar c = coefficients[0];
    const Scalar discriminant = b * b - Scalar(4) * a * c;
    if (!(discriminant > Scalar(0))) {
      return 0;
    }
    const Scalar q = Scalar(-0.5) * (b + (b >= Scalar(0) ? sqrt(discriminant) : -sqrt(discriminant)));
    Scalar candidates[2] = {q / a, q != Scalar(0) ? c / q : Scalar(0)};
    if (candidates[1] < candidates[0]) {
      std::swap(candidates[0], candidates[1]);
    }
    int count = 0;
    for (const Scalar root : candidates) {
      if (root > Scalar(0) && root < Scalar(1)) {
        roots[count++] = root;
      }
    }
    return count;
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
    if ((value_a < Scalar(0) && value_b > Scalar(0) && !falling_only) ||
        (value_a > Scalar(0) && value_b < Scalar(0))) {
      roots[count++] = bracketedRoot(coefficients, degree, breaks[k], breaks[k + 1], value_a, value_b);
    }
    value_a = value_b;
  }
  return count;
}

/// Where a polynomial of degree 3 to 5 falls through zero in (0, 1), decided from its Bernstein coefficients:
/// their sign changes bound its roots, and exactly one sign change means exactly one root (Farin 2002, variation
/// diminishing). Returns 1 (root written), 0 (no + to − change) or −1 (undecided: several roots possible).
template <typename Scalar>
int singleFallingRoot(const Scalar* coefficients, int degree, Scalar& root) noexcept {
  // C(k, j)/C(n, j) for n = 3, 4, 5 (Bernstein from power basis).
  static constexpr double kWeights4[5][5] = {
      {1, 0, 0, 0, 0}, {1, 1.0 / 4, 0, 0, 0}, {1, 2.0 / 4, 1.0 / 6, 0, 0}, {1, 3.0 / 4, 3.0 / 6, 1.0 / 4, 0},
      {1, 1, 1, 1, 1}};
  static constexpr double kWeights5[6][6] = {{1, 0, 0, 0, 0, 0},
                                             {1, 1.0 / 5, 0, 0, 0, 0},
                                             {1, 2.0 / 5, 1.0 / 10, 0, 0, 0},
                                             {1, 3.0 / 5, 3.0 / 10, 1.0 / 10, 0, 0},
                                             {1, 4.0 / 5, 6.0 / 10, 4.0 / 10, 1.0 / 5, 0},
                                             {1, 1, 1, 1, 1, 1}};
  static constexpr double kWeights3[4][4] = {{1, 0, 0, 0}, {1, 1.0 / 3, 0, 0}, {1, 2.0 / 3, 1.0 / 3, 0}, {1, 1, 1, 1}};
  if (degree < 3 || degree > 5) {
    return -1;
  }
  int variations = 0;
  Scalar first = coefficients[0];
  Scalar previous = first;
  Scalar last = first;
  for (int k = 1; k <= degree; ++k) {
    Scalar bernstein = coefficients[0];
    for (int j = 1; j <= k; ++j) {
      const double weight = degree == 3 ? kWeights3[k][j] : (degree == 4 ? kWeights4[k][j] : kWeights5[k][j]);
      bernstein += static_cast<Scalar>(weight) * coefficients[j];
    }
    variations += (bernstein < Scalar(0)) != (previous < Scalar(0)) ? 1 : 0;
    previous = bernstein;
    last = bernstein;
  }
  if (first == Scalar(0) || last == Scalar(0) || variations > 1) {
    return -1;
  }
  if (variations == 0 || !(first > Scalar(0))) {
    return 0;
  }
  root = bracketedRoot(coefficients, degree, Scalar(0), Scalar(1), first, last);
  return 1;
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
  FarthestPoint<Scalar> best;
  const Eigen::Index spans = spline.spanCount();
  const auto& times = spline.times();
  // The interpolated points first, so that the bound below prunes as many spans as possible.
  best.time = spline.startTime();
  best.squared_distance = (spline.spanPolynomial(0).col(0) - centre).squaredNorm();
  for (Eigen::Index i = 0; i < spans; ++i) {
    const auto e = spline.spanPolynomial(i);
    const Scalar end_value = (e.col(0) + e.col(1) + e.col(2) + e.col(3) - centre).squaredNorm();
    if (end_value > best.squared_distance) {
      best = {end_value, times(i + 1), i};
    }
  }
  // A bound within round-off of the best value cannot hide a larger maximum worth finding.
  const Scalar slack = Scalar(1) + Scalar(16) * Eigen::NumTraits<Scalar>::epsilon();
  for (Eigen::Index i = 0; i < spans; ++i) {
    const auto e = spline.spanPolynomial(i);
    Point q[4] = {e.col(0) - centre, e.col(1), e.col(2), e.col(3)};
    Scalar f[7];
    for (int m = 0; m <= 6; ++m) {
      f[m] = Scalar(0);
      for (int a = (m > 3 ? m - 3 : 0); a <= (m < 3 ? m : 3); ++a) {
        f[m] += q[a].dot(q[m - a]);
      }
    }
    // Bernstein coefficients bₖ = Σⱼ C(k, j)/C(6, j)·fⱼ; their maximum bounds f on [0, 1].
    static constexpr double kWeights[7][7] = {
        {1, 0, 0, 0, 0, 0, 0},
        {1, 1.0 / 6, 0, 0, 0, 0, 0},
        {1, 2.0 / 6, 1.0 / 15, 0, 0, 0, 0},
        {1, 3.0 / 6, 3.0 / 15, 1.0 / 20, 0, 0, 0},
        {1, 4.0 / 6, 6.0 / 15, 4.0 / 20, 1.0 / 15, 0, 0},
        {1, 5.0 / 6, 10.0 / 15, 10.0 / 20, 5.0 / 15, 1.0 / 6, 0},
        {1, 1, 1, 1, 1, 1, 1}};
    Scalar bound = f[0];
    for (int k = 1; k <= 6; ++k) {
      Scalar bernstein = f[0];
      for (int j = 1; j <= k; ++j) {
        bernstein += static_cast<Scalar>(kWeights[k][j]) * f[j];
      }
      bound = bernstein > bound ? bernstein : bound;
    }
    if (!(bound > slack * best.squared_distance)) {
      continue;
    }
    Scalar slope_coefficients[6];
    for (int k = 0; k < 6; ++k) {
      slope_coefficients[k] = static_cast<Scalar>(k + 1) * f[k + 1];
    }
    // A span that starts or ends at rest has f′ = 0 there (up to round-off): divide those roots out, f′ = s·g or
    // (1 − s)·g, so that they can neither hide nor fake a sign change inside.
    using std::abs;
    Scalar inner[6];
    int inner_degree = 5;
    Scalar scale(0);
    for (int k = 0; k < 6; ++k) {
      inner[k] = slope_coefficients[k];
      scale += abs(inner[k]);
    }
    const Scalar negligible = Scalar(64) * Eigen::NumTraits<Scalar>::epsilon() * scale;
    if (abs(inner[0]) <= negligible) {
      for (int k = 0; k < inner_degree; ++k) {
        inner[k] = inner[k + 1];
      }
      --inner_degree;
    }
    Scalar at_end(0);
    for (int k = 0; k <= inner_degree; ++k) {
      at_end += inner[k];
    }
    if (abs(at_end) <= negligible && inner_degree > 1) {
      // Synthetic division by (s − 1), negated: p(s) = (1 − s)·g(s) + p(1).
      Scalar quotient[6];
      quotient[inner_degree - 1] = inner[inner_degree];
      for (int k = inner_degree - 1; k >= 1; --k) {
        quotient[k - 1] = inner[k] + quotient[k];
      }
      --inner_degree;
      for (int k = 0; k <= inner_degree; ++k) {
        inner[k] = -quotient[k];
      }
    }
    Scalar critical[6];
    int count = 0;
    const int single = detail::singleFallingRoot(inner, inner_degree, critical[0]);
    if (single >= 0) {
      count = single;
    } else {
      count = detail::signChangesInUnitInterval(inner, inner_degree, critical, true);
    }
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
