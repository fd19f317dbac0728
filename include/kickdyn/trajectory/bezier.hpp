/// @file bezier.hpp
/// Cubic Bezier curves of any dimension on t ∈ [0, 1], and the ball-contact search on a foot contour.
///
/// Units are those of the control points (kickdyn uses metres); derivatives are with respect to the curve
/// parameter t, not time. The contact search answers: where on the curve is the tangent orthogonal to a direction
/// d, and which of those points lies foremost along d (Wenk & Röfer 2014, eq. (3)).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

#include <array>
#include <cstddef>
#include <utility>

namespace kickdyn {

/// A cubic Bezier curve C(t) = Σ B³ᵢ(t)·pᵢ, t ∈ [0, 1], with control points as the columns of a Dim×4 matrix.
/// Invariant: none (any four points); evaluation outside [0, 1] extrapolates the polynomial.
template <typename Scalar, int Dim>
class CubicBezier {
 public:
  using Point = Eigen::Matrix<Scalar, Dim, 1>;
  using ControlPoints = Eigen::Matrix<Scalar, Dim, 4>;

  CubicBezier() : control_points_(ControlPoints::Zero()) {}
  template <typename Derived>
  explicit CubicBezier(const Eigen::MatrixBase<Derived>& control_points) : control_points_(control_points) {}

  const ControlPoints& controlPoints() const noexcept { return control_points_; }

  /// Bernstein polynomial Bⁿᵢ(t) = C(n,i)·tⁱ·(1−t)ⁿ⁻ⁱ on [0, 1] (Wenk & Röfer 2014, eq. (1), corrected).
  static Scalar bernstein(int n, int i, Scalar t) noexcept {
    if (i < 0 || i > n) {
      return Scalar(0);
    }
    Scalar binomial(1);
    for (int k = 1; k <= i; ++k) {
      binomial = binomial * static_cast<Scalar>(n - k + 1) / static_cast<Scalar>(k);
    }
    Scalar value = binomial;
    for (int k = 0; k < i; ++k) {
      value *= t;
    }
    for (int k = 0; k < n - i; ++k) {
      value *= Scalar(1) - t;
    }
    return value;
  }

  /// C(t) (Wenk & Röfer 2014, eq. (1), corrected).
  Point position(Scalar t) const noexcept {
    Point result = bernstein(3, 0, t) * control_points_.col(0);
    for (int i = 1; i < 4; ++i) {
      result += bernstein(3, i, t) * control_points_.col(i);
    }
    return result;
  }

  /// dC/dt = 3·Σ (pᵢ₊₁ − pᵢ)·B²ᵢ(t) (Wenk & Röfer 2014, eq. (2)).
  Point velocity(Scalar t) const noexcept {
    Point result = Point::Zero(control_points_.rows());
    for (int i = 0; i < 3; ++i) {
      result += (Scalar(3) * bernstein(2, i, t)) * (control_points_.col(i + 1) - control_points_.col(i));
    }
    return result;
  }

  /// d²C/dt² = 6·Σ (pᵢ₊₂ − 2pᵢ₊₁ + pᵢ)·B¹ᵢ(t) (Farin 2002, derivative of a Bezier curve).
  Point acceleration(Scalar t) const noexcept {
    Point result = Point::Zero(control_points_.rows());
    for (int i = 0; i < 2; ++i) {
      result += (Scalar(6) * bernstein(1, i, t)) *
                (control_points_.col(i + 2) - Scalar(2) * control_points_.col(i + 1) + control_points_.col(i));
    }
    return result;
  }

  /// The same curve with every point mapped by a diagonal scaling (e.g. diag(1, −1) mirrors y).
  template <typename Derived>
  CubicBezier scaled(const Eigen::MatrixBase<Derived>& axis_scale) const {
    return CubicBezier(axis_scale.asDiagonal() * control_points_);
  }

  template <typename NewScalar>
  CubicBezier<NewScalar, Dim> cast() const {
    return CubicBezier<NewScalar, Dim>(control_points_.template cast<NewScalar>());
  }

 private:
  ControlPoints control_points_;
};

/// Every t ∈ [0, 1] with C′(t)·d = 0 (Wenk & Röfer 2014, eq. (3)), ascending; returns how many (0, 1 or 2).
///
/// C′(t)·d = 3·(q₀(1−t)² + 2q₁t(1−t) + q₂t²) with qᵢ = (pᵢ₊₁ − pᵢ)·d, a quadratic solved without cancellation
/// (the larger-magnitude root first, the other from the product of the roots). A leading coefficient that is
/// round-off relative to the q's makes it linear; a polynomial that vanishes identically (d orthogonal to a straight
/// contour) has no isolated root and gives 0. Roots within a few ulps outside [0, 1] are clamped onto it.
template <typename Scalar, int Dim, typename Derived>
int tangentOrthogonalParameters(const CubicBezier<Scalar, Dim>& curve, const Eigen::MatrixBase<Derived>& direction,
                                std::array<Scalar, 2>& parameters) noexcept {
  using std::abs;
  using std::sqrt;
  const auto& p = curve.controlPoints();
  const Scalar q0 = (p.col(1) - p.col(0)).dot(direction);
  const Scalar q1 = (p.col(2) - p.col(1)).dot(direction);
  const Scalar q2 = (p.col(3) - p.col(2)).dot(direction);
  // Power form a·t² + b·t + c of the bracket above.
  const Scalar a = q0 - Scalar(2) * q1 + q2;
  const Scalar b = Scalar(2) * (q1 - q0);
  const Scalar c = q0;
  const Scalar scale = abs(q0) + abs(q1) + abs(q2);
  const Scalar tiny = Scalar(64) * Eigen::NumTraits<Scalar>::epsilon() * scale;
  const Scalar slack = Scalar(16) * Eigen::NumTraits<Scalar>::epsilon();

  std::array<Scalar, 2> candidates{};
  std::size_t candidate_count = 0;
  if (!(scale > Scalar(0))) {
    return 0;
  }
  if (abs(a) <= tiny) {
    if (abs(b) <= tiny) {
      return 0;  // constant: no root, or identically zero (no isolated contact point)
    }
    candidates[candidate_count++] = -c / b;
  } else {
    const Scalar discriminant = b * b - Scalar(4) * a * c;
    if (discriminant < Scalar(0)) {
      return 0;
    }
    const Scalar root = sqrt(discriminant);
    const Scalar q = Scalar(-0.5) * (b + (b >= Scalar(0) ? root : -root));
    if (q == Scalar(0)) {
      candidates[candidate_count++] = Scalar(0);  // b = c = 0: double root at t = 0
    } else {
      candidates[candidate_count++] = q / a;
      candidates[candidate_count++] = c / q;
    }
  }
  std::size_t count = 0;
  for (std::size_t k = 0; k < candidate_count; ++k) {
    Scalar t = candidates[k];
    if (!(t >= -slack && t <= Scalar(1) + slack)) {
      continue;
    }
    t = t < Scalar(0) ? Scalar(0) : (t > Scalar(1) ? Scalar(1) : t);
    if (count == 1 && parameters[0] == t) {
      continue;
    }
    parameters[count++] = t;
  }
  if (count == 2 && parameters[1] < parameters[0]) {
    std::swap(parameters[0], parameters[1]);
  }
  return static_cast<int>(count);
}

/// The contact parameter t_bc: among the t with C′(t)·d = 0 (Wenk & Röfer 2014, eq. (3)), those where C·d has a
/// local maximum (C″(t)·d ≤ 0, the contour bulges towards d), and of these the one foremost along d.
/// Status::NoContactPoint when there is none (e.g. d points backwards out of a front contour).
template <typename Scalar, int Dim, typename Derived>
Status foremostContactParameter(const CubicBezier<Scalar, Dim>& curve, const Eigen::MatrixBase<Derived>& direction,
                                Scalar& contact_parameter) noexcept {
  std::array<Scalar, 2> parameters{};
  const int count = tangentOrthogonalParameters(curve, direction, parameters);
  bool found = false;
  Scalar best_height(0);
  for (int k = 0; k < count; ++k) {
    const Scalar t = parameters[static_cast<std::size_t>(k)];
    if (curve.acceleration(t).dot(direction) > Scalar(0)) {
      continue;  // a local minimum along d: the back side of the contour
    }
    const Scalar height = curve.position(t).dot(direction);
    if (!found || height > best_height) {
      found = true;
      best_height = height;
      contact_parameter = t;
    }
  }
  return found ? Status::Ok : Status::NoContactPoint;
}

}  // namespace kickdyn
