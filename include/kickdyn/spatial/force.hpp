/// @file force.hpp
/// Spatial force vectors (wrenches, momenta) and the dual cross product `m ×* f`.
///
/// Featherstone order [angular; linear]: a force is (n_O; f), the moment n_O about the origin O of the frame it is
/// expressed in and the force f [N m; N]; a momentum is (angular momentum about O; linear momentum).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/spatial/motion.hpp"

namespace kickdyn {

/// A spatial force (n_O; f) [N m; N] or momentum [kg m²/s; kg m/s], expressed in one frame about its origin.
template <typename Scalar>
using ForceVector = Eigen::Matrix<Scalar, 6, 1>;

/// m ×* f = (ω × n + v × f; ω × f), the derivative of the force f moving with velocity m; m ×* = −(m×)ᵀ.
// Featherstone 2008, eq. (2.32)
template <typename DerivedM, typename DerivedF>
ForceVector<typename DerivedM::Scalar> crossForce(const Eigen::MatrixBase<DerivedM>& m,
                                                  const Eigen::MatrixBase<DerivedF>& f) {
  using Scalar = typename DerivedM::Scalar;
  const Eigen::Matrix<Scalar, 3, 1> w = m.template head<3>();
  const Eigen::Matrix<Scalar, 3, 1> v = m.template tail<3>();
  const Eigen::Matrix<Scalar, 3, 1> n = f.template head<3>();
  const Eigen::Matrix<Scalar, 3, 1> force = f.template tail<3>();
  ForceVector<Scalar> result;
  result.template head<3>() = w.cross(n) + v.cross(force);
  result.template tail<3>() = w.cross(force);
  return result;
}

/// The 6×6 matrix m×* = −(m×)ᵀ.
// Featherstone 2008, eq. (2.32)
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 6, 6> crossForceMatrix(const Eigen::MatrixBase<Derived>& m) {
  return -crossMotionMatrix(m).transpose();
}

}  // namespace kickdyn
