/// @file motion.hpp
/// Spatial motion vectors (velocities, accelerations, joint axes) and their cross product `m₁ × m₂`.
///
/// Featherstone order [angular; linear]: a motion is (ω; v_O), with v_O the velocity of the body-fixed point that
/// currently coincides with the origin O of the coordinate frame the vector is expressed in (docs/conventions.md).
#pragma once

#include "kickdyn/config.hpp"

namespace kickdyn {

/// A spatial motion vector (ω; v_O) [rad/s; m/s] or its rate [rad/s²; m/s²], expressed in one frame about its origin.
template <typename Scalar>
using MotionVector = Eigen::Matrix<Scalar, 6, 1>;

/// The cross-product matrix [v]× with [v]× w = v × w.
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 3> skew(const Eigen::MatrixBase<Derived>& v) {
  using Scalar = typename Derived::Scalar;
  Eigen::Matrix<Scalar, 3, 3> m;
  m << Scalar(0), -v(2), v(1), v(2), Scalar(0), -v(0), -v(1), v(0), Scalar(0);
  return m;
}

/// m₁ × m₂ = (ω₁ × ω₂; ω₁ × v₂ + v₁ × ω₂), the derivative of m₂ moving with velocity m₁.
// Featherstone 2008, eq. (2.31)
template <typename DerivedA, typename DerivedB>
MotionVector<typename DerivedA::Scalar> crossMotion(const Eigen::MatrixBase<DerivedA>& m1,
                                                    const Eigen::MatrixBase<DerivedB>& m2) {
  using Scalar = typename DerivedA::Scalar;
  const Eigen::Matrix<Scalar, 3, 1> w1 = m1.template head<3>();
  const Eigen::Matrix<Scalar, 3, 1> v1 = m1.template tail<3>();
  const Eigen::Matrix<Scalar, 3, 1> w2 = m2.template head<3>();
  const Eigen::Matrix<Scalar, 3, 1> v2 = m2.template tail<3>();
  MotionVector<Scalar> result;
  result.template head<3>() = w1.cross(w2);
  result.template tail<3>() = w1.cross(v2) + v1.cross(w2);
  return result;
}

/// The 6×6 matrix m× with (m×) m₂ = m × m₂.
// Featherstone 2008, eq. (2.31)
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 6, 6> crossMotionMatrix(const Eigen::MatrixBase<Derived>& m) {
  using Scalar = typename Derived::Scalar;
  Eigen::Matrix<Scalar, 6, 6> result = Eigen::Matrix<Scalar, 6, 6>::Zero();
  result.template topLeftCorner<3, 3>() = skew(m.template head<3>());
  result.template bottomRightCorner<3, 3>() = skew(m.template head<3>());
  result.template bottomLeftCorner<3, 3>() = skew(m.template tail<3>());
  return result;
}

}  // namespace kickdyn
