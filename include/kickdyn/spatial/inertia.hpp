/// @file inertia.hpp
/// Spatial inertia of a rigid body (or of a set of bodies) about the origin of the frame it is expressed in.
///
/// Ten numbers: mass m [kg], first moment h = m·c [kg m] (c the centre of mass), rotational inertia J about the
/// frame's origin [kg m²] (symmetric). As a 6×6 matrix acting on motions (ω; v): I = [[J, h×], [−h×, m·1]].
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/spatial/force.hpp"
#include "kickdyn/spatial/motion.hpp"

namespace kickdyn {

namespace detail {
/// m = [[a00, a10, a20], [a10, a11, a21], [a20, a21, a22]].
/// The entries are taken as Scalar (not deduced), so expression types such as AutoDiffScalar's convert.
template <typename T>
struct NonDeduced {
  using type = T;
};

template <typename Scalar>
EIGEN_ALWAYS_INLINE void setSymmetric(Eigen::Matrix<Scalar, 3, 3>& m, const typename NonDeduced<Scalar>::type& a00,
                                      const typename NonDeduced<Scalar>::type& a10,
                                      const typename NonDeduced<Scalar>::type& a20,
                                      const typename NonDeduced<Scalar>::type& a11,
                                      const typename NonDeduced<Scalar>::type& a21,
                                      const typename NonDeduced<Scalar>::type& a22) noexcept {
  m(0, 0) = a00;
  m(1, 0) = a10;
  m(2, 0) = a20;
  m(0, 1) = a10;
  m(1, 1) = a11;
  m(2, 1) = a21;
  m(0, 2) = a20;
  m(1, 2) = a21;
  m(2, 2) = a22;
}
}  // namespace detail

/// Invariant: `rotational` is symmetric. A zero-mass value with nonzero h and J is allowed: it represents an inertia
/// rate İ (whose mass part is 0), see rate().
template <typename Scalar>
struct SpatialInertia {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Scalar mass = Scalar(0);                             ///< m [kg]
  Vector3 first_moment = Vector3::Zero();              ///< h = m·c [kg m]
  Matrix3 rotational = Matrix3::Zero();                ///< J about the frame origin [kg m²]

  /// A body of mass m, centre of mass c and inertia Ī about c (all in this frame):
  /// J = Ī + m(|c|²·1 − c cᵀ) (parallel-axis theorem).
  // Featherstone 2008, eq. (2.63)
  static SpatialInertia fromCom(Scalar mass, const Vector3& com, const Matrix3& inertia_about_com) {
    SpatialInertia inertia;
    inertia.mass = mass;
    inertia.first_moment = mass * com;
    inertia.rotational = inertia_about_com + mass * (com.squaredNorm() * Matrix3::Identity() - com * com.transpose());
    return inertia;
  }

  /// Centre of mass h/m; the origin for a massless body.
  Vector3 com() const {
    return mass > Scalar(0) ? Vector3(first_moment / mass) : Vector3::Zero();
  }

  /// Ī = J − m(|c|²·1 − c cᵀ), the rotational inertia about the centre of mass.
  Matrix3 inertiaAboutCom() const {
    const Vector3 c = com();
    return rotational - mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
  }

  /// I·m = (Jω + h×v; m v − h×ω): the momentum of a body moving with m, or the force for an acceleration m.
  // Featherstone 2008, eq. (2.62)
  ForceVector<Scalar> operator*(const MotionVector<Scalar>& motion) const {
    const Vector3 w = motion.template head<3>();
    const Vector3 v = motion.template tail<3>();
    ForceVector<Scalar> result;
    result.template head<3>() = rotational * w + first_moment.cross(v);
    result.template tail<3>() = mass * v - first_moment.cross(w);
    return result;
  }

  SpatialInertia& operator+=(const SpatialInertia& other) {
    mass += other.mass;
    first_moment += other.first_moment;
    rotational += other.rotational;
    return *this;
  }

  friend SpatialInertia operator+(SpatialInertia a, const SpatialInertia& b) { return a += b; }

  /// İ = v×*·I − I·v×, the time derivative of this inertia (in a fixed frame) when the body moves with velocity v:
  /// mass 0, ḣ = ω×h + m v_O, J̇ = [ω×, J] + 2(h·v_O)·1 − v_O hᵀ − h v_Oᵀ.
  // Carpentier & Mansard 2018, Sect. III (İ = v×* I − I v×); kickdyn ZMP-derivative note, Sect. 1
  SpatialInertia rate(const MotionVector<Scalar>& velocity) const {
    const Vector3 w = velocity.template head<3>();
    const Vector3 v = velocity.template tail<3>();
    SpatialInertia result;
    result.mass = Scalar(0);
    result.first_moment = w.cross(first_moment) + mass * v;
    Matrix3 w_cross_j;
    for (int k = 0; k < 3; ++k) {
      w_cross_j.col(k) = w.cross(rotational.col(k));
    }
    const Scalar two_h_dot_v = Scalar(2) * first_moment.dot(v);
    // The six independent entries, written out (GCC -O2 leaves a triangular loop rolled).
    auto entry = [&](int row, int col) {
      return w_cross_j(row, col) + w_cross_j(col, row) - v(row) * first_moment(col) - first_moment(row) * v(col);
    };
    detail::setSymmetric(result.rotational, entry(0, 0) + two_h_dot_v, entry(1, 0), entry(2, 0), entry(1, 1) + two_h_dot_v,
                 entry(2, 1), entry(2, 2) + two_h_dot_v);
    return result;
  }

  /// The 6×6 matrix [[J, h×], [−h×, m·1]] acting on motion vectors.
  Eigen::Matrix<Scalar, 6, 6> matrix() const {
    Eigen::Matrix<Scalar, 6, 6> m;
    m.template topLeftCorner<3, 3>() = rotational;
    m.template topRightCorner<3, 3>() = skew(first_moment);
    m.template bottomLeftCorner<3, 3>() = -skew(first_moment);
    m.template bottomRightCorner<3, 3>() = mass * Matrix3::Identity();
    return m;
  }

  template <typename NewScalar>
  SpatialInertia<NewScalar> cast() const {
    SpatialInertia<NewScalar> result;
    result.mass = static_cast<NewScalar>(mass);
    result.first_moment = first_moment.template cast<NewScalar>();
    result.rotational = rotational.template cast<NewScalar>();
    return result;
  }
};

}  // namespace kickdyn
