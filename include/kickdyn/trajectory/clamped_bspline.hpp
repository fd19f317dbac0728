/// @file clamped_bspline.hpp
/// Clamped cubic B-spline interpolation: the C² cubic through n+1 points at strictly increasing times with zero
/// velocity at both ends (Wenk & Röfer 2014, eqs. (4)–(6), corrected), and its evaluation up to the jerk.
///
/// Units: times in s, points in the caller's length unit (kickdyn: m in the support-foot sole frame); velocity,
/// acceleration and jerk are time derivatives. Knot vector (usual, non-Farin notation):
/// `[t0, t0, t0, t0, t1, …, t_{n−1}, tn, tn, tn, tn]`, n+3 de Boor points, of which d0 = d1 = r0 and
/// d_{n+1} = d_{n+2} = rn (zero end velocity); the rest solve a tridiagonal system (Thomas algorithm, no pivoting:
/// B-spline collocation matrices are totally positive, de Boor 1978). Spans are half-open [t_i, t_{i+1}), the last
/// one closed. Outside [t0, tn] the time is clamped onto the interval (velocity is then exactly 0, acceleration and
/// jerk are the boundary values); a NaN time evaluates at t0.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

#include <algorithm>

namespace kickdyn {

/// Clamped cubic interpolating B-spline of dimension Dim through NumPoints points (Eigen::Dynamic: runtime count).
/// Invariant after a successful interpolate(): B(t_i) = r_i, B′(t0) = B′(tn) = 0, B ∈ C²[t0, tn].
/// Evaluation is noexcept and allocation-free; interpolate() allocates only in the dynamic variant, and only when
/// the point count differs from the one the spline was sized for (construct it with the count to avoid that).
template <typename Scalar, int Dim, int NumPoints = Eigen::Dynamic>
class ClampedCubicBSpline {
  static_assert(NumPoints == Eigen::Dynamic || NumPoints >= 2, "a spline needs at least two points");
  static constexpr int fixedOr(int value) { return NumPoints == Eigen::Dynamic ? Eigen::Dynamic : value; }

 public:
  static constexpr int kSpans = fixedOr(NumPoints - 1);
  static constexpr int kControlPoints = fixedOr(NumPoints + 2);
  static constexpr int kKnots = fixedOr(NumPoints + 6);
  static constexpr bool kFixedSize = NumPoints != Eigen::Dynamic;

  using Point = Eigen::Matrix<Scalar, Dim, 1>;
  using Times = Eigen::Matrix<Scalar, NumPoints, 1>;
  using ControlPoints = Eigen::Matrix<Scalar, Dim, kControlPoints>;
  using KnotVector = Eigen::Matrix<Scalar, kKnots, 1>;
  /// Per span i the cubic in s = (t − t_i)/(t_{i+1} − t_i) ∈ [0, 1]: columns 4i..4i+3 hold e₀..e₃ of
  /// B = e₀ + e₁s + e₂s² + e₃s³.
  using SpanPolynomials = Eigen::Matrix<Scalar, Dim, fixedOr(4 * (NumPoints - 1))>;
  using SpanPolynomial = Eigen::Matrix<Scalar, Dim, 4>;

  /// A fixed-size spline starts as the constant 0 on [0, 1]; a dynamic one sized for `points` does the same.
  explicit ClampedCubicBSpline(Eigen::Index points = kFixedSize ? NumPoints : 2) { resize(points); }

  /// Sizes the storage (dynamic variant; configuration time, allocates) and resets to the constant 0 on [0, 1].
  void resize(Eigen::Index points) {
    KICKDYN_ASSERT(points >= 2 && (!kFixedSize || points == NumPoints));
    times_.resize(points);
    knots_.resize(points + 6);
    control_points_.resize(Dim, points + 2);
    polynomials_.resize(Dim, 4 * (points - 1));
    inverse_span_length_.resize(points - 1);
    elimination_.resize(points);
    for (Eigen::Index i = 0; i < points; ++i) {
      times_(i) = static_cast<Scalar>(i) / static_cast<Scalar>(points - 1);
    }
    control_points_.setZero();
    polynomials_.setZero();
    for (Eigen::Index i = 0; i + 1 < points; ++i) {
      inverse_span_length_(i) = Scalar(1) / (times_(i + 1) - times_(i));
    }
    buildKnotVector();
  }

  /// Interpolates `points` (Dim × count, column i reached at times(i)). Status::DimensionMismatch for sizes that
  /// do not fit, InvalidInput for NaN/Inf, KnotsNotIncreasing unless times are strictly increasing; on any refusal
  /// the spline keeps its previous curve (Wenk & Röfer 2014, eqs. (4)–(6), corrected).
  template <typename TimesDerived, typename PointsDerived>
  Status interpolate(const Eigen::MatrixBase<TimesDerived>& times,
                     const Eigen::MatrixBase<PointsDerived>& points) noexcept(kFixedSize) {
    const Eigen::Index count = times.size();
    if (count < 2 || points.cols() != count || points.rows() != Dim || (kFixedSize && count != NumPoints)) {
      return Status::DimensionMismatch;
    }
    if (!times.allFinite() || !points.allFinite()) {
      return Status::InvalidInput;
    }
    for (Eigen::Index i = 0; i + 1 < count; ++i) {
      if (!(times(i + 1) > times(i))) {
        return Status::KnotsNotIncreasing;
      }
    }
    if (count != times_.size()) {
      resize(count);
    }
    times_ = times;
    buildKnotVector();
    solveControlPoints(points);
    buildSpanPolynomials(points);
    return Status::Ok;
  }

  /// Position, velocity and acceleration at time t (clamped onto [t0, tn]).
  void evaluate(Scalar t, Point& position, Point& velocity, Point& acceleration) const noexcept {
    Scalar s;
    Scalar inverse_length;
    const auto e = locate(t, s, inverse_length);
    position = e.col(0) + s * (e.col(1) + s * (e.col(2) + s * e.col(3)));
    velocity = inverse_length * (e.col(1) + s * (Scalar(2) * e.col(2) + (Scalar(3) * s) * e.col(3)));
    acceleration = (inverse_length * inverse_length) * (Scalar(2) * e.col(2) + (Scalar(6) * s) * e.col(3));
  }

  Point position(Scalar t) const noexcept {
    Scalar s;
    Scalar inverse_length;
    const auto e = locate(t, s, inverse_length);
    return e.col(0) + s * (e.col(1) + s * (e.col(2) + s * e.col(3)));
  }

  Point velocity(Scalar t) const noexcept {
    Point p;
    Point v;
    Point a;
    evaluate(t, p, v, a);
    return v;
  }

  Point acceleration(Scalar t) const noexcept {
    Point p;
    Point v;
    Point a;
    evaluate(t, p, v, a);
    return a;
  }

  /// Third time derivative: constant on each span (right-hand value at a knot).
  Point jerk(Scalar t) const noexcept {
    Scalar s;
    Scalar inverse_length;
    const auto e = locate(t, s, inverse_length);
    return (Scalar(6) * inverse_length * inverse_length * inverse_length) * e.col(3);
  }

  Eigen::Index pointCount() const noexcept { return times_.size(); }
  Eigen::Index spanCount() const noexcept { return times_.size() - 1; }
  Scalar startTime() const noexcept { return times_(0); }
  Scalar endTime() const noexcept { return times_(times_.size() - 1); }
  /// Interpolation times t0 … tn (the "knots" of the kick: one per reference point).
  const Times& times() const noexcept { return times_; }
  /// Full clamped knot vector (count + 6 entries).
  const KnotVector& knotVector() const noexcept { return knots_; }
  /// De Boor points d0 … d_{n+2} as columns.
  const ControlPoints& controlPoints() const noexcept { return control_points_; }
  /// The cubic of span i in its normalised parameter s ∈ [0, 1] (see SpanPolynomials).
  SpanPolynomial spanPolynomial(Eigen::Index span) const noexcept {
    return polynomials_.template middleCols<4>(4 * span);
  }

  template <typename NewScalar>
  ClampedCubicBSpline<NewScalar, Dim, NumPoints> cast() const {
    ClampedCubicBSpline<NewScalar, Dim, NumPoints> result(pointCount());
    (void)result.interpolate(times_.template cast<NewScalar>(), interpolatedPoints().template cast<NewScalar>());
    return result;
  }

  /// The points the spline passes through, B(t_i), recovered from the span polynomials.
  Eigen::Matrix<Scalar, Dim, NumPoints> interpolatedPoints() const {
    Eigen::Matrix<Scalar, Dim, NumPoints> points(Dim, pointCount());
    for (Eigen::Index i = 0; i < spanCount(); ++i) {
      points.col(i) = polynomials_.col(4 * i);
    }
    points.col(spanCount()) = control_points_.col(control_points_.cols() - 1);
    return points;
  }

 private:
  using Elimination = Eigen::Matrix<Scalar, NumPoints, 1>;

  void buildKnotVector() noexcept {
    const Eigen::Index n = times_.size() - 1;
    for (Eigen::Index k = 0; k < 3; ++k) {
      knots_(k) = times_(0);
      knots_(n + 4 + k) = times_(n);
    }
    for (Eigen::Index k = 0; k <= n; ++k) {
      knots_(k + 3) = times_(k);
    }
  }

  /// Cubic B-spline basis N_{span−3..span}(u) on the span u_span ≤ u < u_{span+1} (Cox–de Boor recursion,
  /// Wenk & Röfer 2014, eq. (5), corrected).
  void basis(Eigen::Index span, Scalar u, Scalar (&values)[4]) const noexcept {
    Scalar left[4];
    Scalar right[4];
    values[0] = Scalar(1);
    for (int j = 1; j <= 3; ++j) {
      left[j] = u - knots_(span + 1 - j);
      right[j] = knots_(span + j) - u;
      Scalar saved(0);
      for (int r = 0; r < j; ++r) {
        const Scalar temp = values[r] / (right[r + 1] + left[j - r]);
        values[r] = saved + right[r + 1] * temp;
        saved = left[j - r] * temp;
      }
      values[j] = saved;
    }
  }

  /// De Boor points from B(t_k) = r_k at the interior times: row k reads N_k d_k + N_{k+1} d_{k+1} + N_{k+2} d_{k+2}
  /// = r_k with d0 = d1 = r0 and d_{n+1} = d_{n+2} = rn known (Wenk & Röfer 2014, eq. (4)).
  template <typename PointsDerived>
  void solveControlPoints(const Eigen::MatrixBase<PointsDerived>& points) noexcept {
    const Eigen::Index n = times_.size() - 1;
    control_points_.col(0) = points.col(0);
    control_points_.col(1) = points.col(0);
    control_points_.col(n + 1) = points.col(n);
    control_points_.col(n + 2) = points.col(n);
    // Forward elimination: the unknown d_{k+1} of row k is stored in control_points_.col(k + 1) as it is reduced.
    for (Eigen::Index k = 1; k < n; ++k) {
      Scalar values[4];
      basis(k + 3, times_(k), values);
      const Scalar lower = values[0];
      Scalar diagonal = values[1];
      const Scalar upper = values[2];
      Point rhs = points.col(k);
      if (k == 1) {
        rhs -= lower * control_points_.col(1);
      } else {
        diagonal -= lower * elimination_(k - 1);
        rhs -= lower * control_points_.col(k);
      }
      if (k == n - 1) {
        rhs -= upper * control_points_.col(n + 1);
        elimination_(k) = Scalar(0);
      } else {
        elimination_(k) = upper / diagonal;
      }
      control_points_.col(k + 1) = rhs / diagonal;
    }
    for (Eigen::Index k = n - 2; k >= 1; --k) {
      control_points_.col(k + 1) -= elimination_(k) * control_points_.col(k + 2);
    }
  }

  /// Each span's Bezier points, hence its cubic: the ends are the interpolated points; the inner two are the
  /// blossoms b(t_i, t_i, t_{i+1}) and b(t_i, t_{i+1}, t_{i+1}), which lie on the de Boor leg d_{i+1} d_{i+2}
  /// (d_{i+1} = b(u_{i+2}, t_i, t_{i+1}), d_{i+2} = b(t_i, t_{i+1}, u_{i+5}); blossoms are affine in each argument,
  /// Farin 2002).
  template <typename PointsDerived>
  void buildSpanPolynomials(const Eigen::MatrixBase<PointsDerived>& points) noexcept {
    for (Eigen::Index i = 0; i < spanCount(); ++i) {
      const Scalar before = knots_(i + 2);
      const Scalar a = times_(i);
      const Scalar b = times_(i + 1);
      const Scalar after = knots_(i + 5);
      const Scalar inverse_leg = Scalar(1) / (after - before);
      const Point leg = control_points_.col(i + 2) - control_points_.col(i + 1);
      const Point b0 = points.col(i);
      const Point b1 = control_points_.col(i + 1) + ((a - before) * inverse_leg) * leg;
      const Point b2 = control_points_.col(i + 1) + ((b - before) * inverse_leg) * leg;
      const Point b3 = points.col(i + 1);
      polynomials_.col(4 * i) = b0;
      polynomials_.col(4 * i + 1) = Scalar(3) * (b1 - b0);
      polynomials_.col(4 * i + 2) = Scalar(3) * (b2 - Scalar(2) * b1 + b0);
      polynomials_.col(4 * i + 3) = b3 - Scalar(3) * b2 + Scalar(3) * b1 - b0;
      inverse_span_length_(i) = Scalar(1) / (b - a);
    }
  }

  /// The span holding t (half-open spans, last one closed) and t's normalised parameter in it.
  auto locate(Scalar t, Scalar& s, Scalar& inverse_length) const noexcept {
    const Eigen::Index last = spanCount() - 1;
    Eigen::Index span = 0;
    if (!(t > times_(0))) {
      t = times_(0);
    } else if (t >= times_(last + 1)) {
      t = times_(last + 1);
      span = last;
    } else {
      const Scalar* begin = times_.data() + 1;
      span = std::upper_bound(begin, times_.data() + last + 1, t) - begin;
    }
    inverse_length = inverse_span_length_(span);
    s = (t - times_(span)) * inverse_length;
    return polynomials_.template middleCols<4>(4 * span);
  }

  Times times_;
  KnotVector knots_;
  ControlPoints control_points_;
  SpanPolynomials polynomials_;
  Eigen::Matrix<Scalar, kSpans, 1> inverse_span_length_;
  Elimination elimination_;
};

}  // namespace kickdyn
