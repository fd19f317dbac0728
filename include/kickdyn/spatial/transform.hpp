/// @file transform.hpp
/// Rigid transforms between frames and their Plücker form acting on motions, forces and inertias.
///
/// `a_X_b` holds the rotation a_R_b (b's axes in a) and the translation a_p_b (b's origin in a): a point maps as
/// p_a = a_R_b p_b + a_p_b. Motions map with the 6×6 matrix [[R, 0], [p×R, R]], forces with [[R, p×R], [0, R]]
/// (Featherstone's [angular; linear] order, docs/conventions.md).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/spatial/force.hpp"
#include "kickdyn/spatial/inertia.hpp"
#include "kickdyn/spatial/motion.hpp"

namespace kickdyn {

/// Rotation by `angle` [rad] about the unit vector `axis` (Rodrigues' formula).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rotationAbout(const Eigen::Matrix<Scalar, 3, 1>& axis, const Scalar& angle) {
  using std::cos;
  using std::sin;
  const Eigen::Matrix<Scalar, 3, 3> k = skew(axis);
  return Eigen::Matrix<Scalar, 3, 3>::Identity() + sin(angle) * k + (Scalar(1) - cos(angle)) * (k * k);
}

/// The rigid transform a_X_b. Invariant: `rotation` is orthonormal with determinant +1.
template <typename Scalar>
struct PluckerTransform {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Matrix3 rotation = Matrix3::Identity();   ///< a_R_b
  Vector3 translation = Vector3::Zero();    ///< a_p_b [m]

  static PluckerTransform fromIsometry(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& a_T_b) {
    return {a_T_b.linear(), a_T_b.translation()};
  }

  Vector3 applyToPoint(const Vector3& p_b) const { return rotation * p_b + translation; }

  /// Motion (ω; v_b) about b's origin → (Rω; R v_b + p × Rω) about a's origin.
  // Featherstone 2008, eq. (2.24)
  MotionVector<Scalar> applyToMotion(const MotionVector<Scalar>& m_b) const {
    const Vector3 w = rotation * m_b.template head<3>();
    MotionVector<Scalar> m_a;
    m_a.template head<3>() = w;
    m_a.template tail<3>() = rotation * m_b.template tail<3>() + translation.cross(w);
    return m_a;
  }

  /// Force (n_b; f) about b's origin → (R n_b + p × Rf; Rf) about a's origin.
  // Featherstone 2008, eq. (2.25)
  ForceVector<Scalar> applyToForce(const ForceVector<Scalar>& f_b) const {
    const Vector3 f = rotation * f_b.template tail<3>();
    ForceVector<Scalar> f_a;
    f_a.template head<3>() = rotation * f_b.template head<3>() + translation.cross(f);
    f_a.template tail<3>() = f;
    return f_a;
  }

  /// The same inertia expressed in a about a's origin: h_a = R h_b + m p,
  /// J_a = R J_b Rᵀ − m [p×]² − [p×][Rh_b×] − [Rh_b×][p×].
  // Featherstone 2008, eq. (2.66), in ten-number form
  SpatialInertia<Scalar> applyToInertia(const SpatialInertia<Scalar>& inertia_b) const {
    const Vector3 h = rotation * inertia_b.first_moment;
    const Matrix3 p_cross = skew(translation);
    const Matrix3 h_cross = skew(h);
    SpatialInertia<Scalar> inertia_a;
    inertia_a.mass = inertia_b.mass;
    inertia_a.first_moment = h + inertia_b.mass * translation;
    inertia_a.rotational = rotation * inertia_b.rotational * rotation.transpose() -
                           inertia_b.mass * (p_cross * p_cross) - p_cross * h_cross - h_cross * p_cross;
    return inertia_a;
  }

  /// b_X_a.
  PluckerTransform inverse() const {
    return {rotation.transpose(), -(rotation.transpose() * translation)};
  }

  /// a_X_b · b_X_c = a_X_c.
  friend PluckerTransform operator*(const PluckerTransform& a_X_b, const PluckerTransform& b_X_c) {
    return {a_X_b.rotation * b_X_c.rotation, a_X_b.rotation * b_X_c.translation + a_X_b.translation};
  }

  /// The 6×6 motion transform [[R, 0], [p×R, R]]; its inverse transpose maps forces.
  // Featherstone 2008, eq. (2.24)
  Eigen::Matrix<Scalar, 6, 6> motionMatrix() const {
    Eigen::Matrix<Scalar, 6, 6> x = Eigen::Matrix<Scalar, 6, 6>::Zero();
    x.template topLeftCorner<3, 3>() = rotation;
    x.template bottomRightCorner<3, 3>() = rotation;
    x.template bottomLeftCorner<3, 3>() = skew(translation) * rotation;
    return x;
  }

  template <typename NewScalar>
  PluckerTransform<NewScalar> cast() const {
    return {rotation.template cast<NewScalar>(), translation.template cast<NewScalar>()};
  }
};

}  // namespace kickdyn
