/// @file symmetric_matrix3.hpp
/// A symmetric 3×3 matrix kept as its six independent entries (rotational inertias and their rates), with the few
/// operations the joint-frame dynamics passes need: the product with a vector, a rotation about z, the shift of an
/// inertia's reference point.
///
/// Entries are named by their row and column in the frame the matrix is expressed in (xy = yx, ...). Units are those
/// of the quantity stored (kg m² for an inertia, kg m²/s for its rate).
#pragma once

#include "kickdyn/config.hpp"

namespace kickdyn {

/// Invariant: represents the symmetric matrix [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]].
template <typename Scalar>
struct SymmetricMatrix3 {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Scalar xx = Scalar(0);
  Scalar yy = Scalar(0);
  Scalar zz = Scalar(0);
  Scalar xy = Scalar(0);
  Scalar xz = Scalar(0);
  Scalar yz = Scalar(0);

  /// The symmetric part (m + mᵀ)/2 of `m`.
  static SymmetricMatrix3 fromMatrix(const Matrix3& m) {
    const Scalar half(0.5);
    return {m(0, 0), m(1, 1), m(2, 2), half * (m(0, 1) + m(1, 0)), half * (m(0, 2) + m(2, 0)),
            half * (m(1, 2) + m(2, 1))};
  }

  Matrix3 matrix() const {
    Matrix3 m;
    m << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    return m;
  }

  EIGEN_ALWAYS_INLINE Vector3 operator*(const Vector3& v) const {
    return Vector3(xx * v(0) + xy * v(1) + xz * v(2), xy * v(0) + yy * v(1) + yz * v(2),
                   xz * v(0) + yz * v(1) + zz * v(2));
  }

  EIGEN_ALWAYS_INLINE SymmetricMatrix3& operator+=(const SymmetricMatrix3& other) {
    xx += other.xx;
    yy += other.yy;
    zz += other.zz;
    xy += other.xy;
    xz += other.xz;
    yz += other.yz;
    return *this;
  }

  /// Rz M Rzᵀ for Rz the rotation by θ about z, given cos θ, sin θ and cos 2θ, sin 2θ.
  EIGEN_ALWAYS_INLINE SymmetricMatrix3 rotatedAboutZ(const Scalar& c, const Scalar& s, const Scalar& c2,
                                                     const Scalar& s2) const {
    // The xy block turns by 2θ: with its mean m and half-difference d of the diagonal, xx' = m + d c2 − xy s2.
    const Scalar half(0.5);
    const Scalar mean = half * (xx + yy);
    const Scalar half_difference = half * (xx - yy);
    const Scalar turned = half_difference * c2 - xy * s2;
    return {mean + turned, mean - turned, zz, half_difference * s2 + xy * c2, c * xz - s * yz, s * xz + c * yz};
  }

  /// Rx M Rxᵀ for Rx the rotation by β about x, given cos β, sin β and cos 2β, sin 2β (rotatedAboutZ with the axes
  /// relabelled x → y → z → x).
  EIGEN_ALWAYS_INLINE SymmetricMatrix3 rotatedAboutX(const Scalar& c, const Scalar& s, const Scalar& c2,
                                                     const Scalar& s2) const {
    const Scalar half(0.5);
    const Scalar mean = half * (yy + zz);
    const Scalar half_difference = half * (yy - zz);
    const Scalar turned = half_difference * c2 - yz * s2;
    return {xx, mean + turned, mean - turned, c * xy - s * xz, s * xy + c * xz, half_difference * s2 + yz * c2};
  }

  /// R M Rᵀ for any rotation (or matrix) R, written out (Eigen's 3×3 products stay calls in the flattened passes).
  SymmetricMatrix3 rotated(const Matrix3& r) const {
    Matrix3 rm;
    for (int row = 0; row < 3; ++row) {
      rm(row, 0) = r(row, 0) * xx + r(row, 1) * xy + r(row, 2) * xz;
      rm(row, 1) = r(row, 0) * xy + r(row, 1) * yy + r(row, 2) * yz;
      rm(row, 2) = r(row, 0) * xz + r(row, 1) * yz + r(row, 2) * zz;
    }
    auto entry = [&](int row, int col) {
      return rm(row, 0) * r(col, 0) + rm(row, 1) * r(col, 1) + rm(row, 2) * r(col, 2);
    };
    return {entry(0, 0), entry(1, 1), entry(2, 2), entry(0, 1), entry(0, 2), entry(1, 2)};
  }

  /// M + 2(k·r)·1 − (k rᵀ + r kᵀ): with k = h + m r/2 this moves the rotational inertia of a body of mass m and first
  /// moment h from a point o to the point o − r (so that o sits at r from it); with k = ḣ, m = 0, the same for the
  /// inertia's rate.
  // Featherstone 2008, eq. (2.63) (parallel-axis theorem), written for the difference of the two points
  EIGEN_ALWAYS_INLINE SymmetricMatrix3 shifted(const Vector3& k, const Vector3& r) const {
    const Scalar kr = k(0) * r(0) + k(1) * r(1) + k(2) * r(2);
    const Scalar two_kr = kr + kr;
    const Scalar k0r0 = k(0) * r(0);
    const Scalar k1r1 = k(1) * r(1);
    const Scalar k2r2 = k(2) * r(2);
    return {xx + (two_kr - (k0r0 + k0r0)), yy + (two_kr - (k1r1 + k1r1)), zz + (two_kr - (k2r2 + k2r2)),
            xy - (k(0) * r(1) + r(0) * k(1)), xz - (k(0) * r(2) + r(0) * k(2)), yz - (k(1) * r(2) + r(1) * k(2))};
  }

  template <typename NewScalar>
  SymmetricMatrix3<NewScalar> cast() const {
    return {static_cast<NewScalar>(xx), static_cast<NewScalar>(yy), static_cast<NewScalar>(zz),
            static_cast<NewScalar>(xy), static_cast<NewScalar>(xz), static_cast<NewScalar>(yz)};
  }
};

}  // namespace kickdyn
