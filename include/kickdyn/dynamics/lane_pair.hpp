/// @file lane_pair.hpp
/// Two quantities that undergo the same operations, processed together: the derivative passes
/// (wrench_derivative_pass.hpp) carry the motion as the pairs (ω, ω̇), (v, a), the subtree sums as (p, f), (L, n)
/// and (J, dJ), and the ZMP-only pass a joint's ∂/∂θ and ∂/∂θ̇ columns as one pair, so that each rotation across a
/// joint, cross product and parallel-axis shift is done once for both: one SSE2 packet for double, the low half of one
/// for float (GCC/Clang vector types), two scalars otherwise.
///
/// Storage: a pair of 3-vectors is a LanePairStorage<Scalar, 3> (model/workspace.hpp; column k = component k of
/// both), a pair of symmetric matrices a LanePairStorage<Scalar, 6> (columns xx, yy, zz, xy, xz, yz). Every operation
/// is the one of the single-quantity functions (frame_rotation.hpp, symmetric_matrix3.hpp) lane by lane, in the same
/// order, so the results are bit-identical to theirs.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/dynamics/frame_rotation.hpp"
#include "kickdyn/model/dynamics_frame.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/spatial/symmetric_matrix3.hpp"

namespace kickdyn {
namespace detail {

/// Two scalars, lane 0 (lo) and lane 1 (hi), for any scalar (the double specialisation below is one SSE2 packet).
template <typename Scalar>
struct LanePair {
  Scalar lo;
  Scalar hi;

  static EIGEN_ALWAYS_INLINE LanePair both(const Scalar& x) { return {x, x}; }
  static EIGEN_ALWAYS_INLINE LanePair lanes(const Scalar& lo, const Scalar& hi) { return {lo, hi}; }
  static EIGEN_ALWAYS_INLINE LanePair load(const Scalar* data) { return {data[0], data[1]}; }
  EIGEN_ALWAYS_INLINE void store(Scalar* data) const {
    data[0] = lo;
    data[1] = hi;
  }
  EIGEN_ALWAYS_INLINE Scalar low() const { return lo; }
  EIGEN_ALWAYS_INLINE Scalar high() const { return hi; }
  friend EIGEN_ALWAYS_INLINE LanePair operator+(const LanePair& a, const LanePair& b) {
    return {a.lo + b.lo, a.hi + b.hi};
  }
  friend EIGEN_ALWAYS_INLINE LanePair operator-(const LanePair& a, const LanePair& b) {
    return {a.lo - b.lo, a.hi - b.hi};
  }
  friend EIGEN_ALWAYS_INLINE LanePair operator*(const LanePair& a, const LanePair& b) {
    return {a.lo * b.lo, a.hi * b.hi};
  }
};

#if defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
/// One SSE2 packet (a GCC/Clang vector type: its operators are always inline inside the flattened passes).
template <>
struct LanePair<double> {
  typedef double Packet __attribute__((vector_size(16), __may_alias__));
  typedef double UnalignedPacket __attribute__((vector_size(16), __may_alias__, aligned(8)));
  Packet v;

  static EIGEN_ALWAYS_INLINE LanePair both(const double& x) { return {Packet{x, x}}; }
  static EIGEN_ALWAYS_INLINE LanePair lanes(const double& lo, const double& hi) { return {Packet{lo, hi}}; }
  static EIGEN_ALWAYS_INLINE LanePair load(const double* data) {
    return {*reinterpret_cast<const UnalignedPacket*>(data)};
  }
  EIGEN_ALWAYS_INLINE void store(double* data) const { *reinterpret_cast<UnalignedPacket*>(data) = v; }
  EIGEN_ALWAYS_INLINE double low() const { return v[0]; }
  EIGEN_ALWAYS_INLINE double high() const { return v[1]; }
  friend EIGEN_ALWAYS_INLINE LanePair operator+(const LanePair& a, const LanePair& b) { return {a.v + b.v}; }
  friend EIGEN_ALWAYS_INLINE LanePair operator-(const LanePair& a, const LanePair& b) { return {a.v - b.v}; }
  friend EIGEN_ALWAYS_INLINE LanePair operator*(const LanePair& a, const LanePair& b) { return {a.v * b.v}; }
};

/// Float: the two lanes as a 64-bit vector (GCC and Clang keep it in the low half of an SSE register).
template <>
struct LanePair<float> {
  typedef float Packet __attribute__((vector_size(8), __may_alias__));
  typedef float UnalignedPacket __attribute__((vector_size(8), __may_alias__, aligned(4)));
  Packet v;

  static EIGEN_ALWAYS_INLINE LanePair both(const float& x) { return {Packet{x, x}}; }
  static EIGEN_ALWAYS_INLINE LanePair lanes(const float& lo, const float& hi) { return {Packet{lo, hi}}; }
  static EIGEN_ALWAYS_INLINE LanePair load(const float* data) {
    return {*reinterpret_cast<const UnalignedPacket*>(data)};
  }
  EIGEN_ALWAYS_INLINE void store(float* data) const { *reinterpret_cast<UnalignedPacket*>(data) = v; }
  EIGEN_ALWAYS_INLINE float low() const { return v[0]; }
  EIGEN_ALWAYS_INLINE float high() const { return v[1]; }
  friend EIGEN_ALWAYS_INLINE LanePair operator+(const LanePair& a, const LanePair& b) { return {a.v + b.v}; }
  friend EIGEN_ALWAYS_INLINE LanePair operator-(const LanePair& a, const LanePair& b) { return {a.v - b.v}; }
  friend EIGEN_ALWAYS_INLINE LanePair operator*(const LanePair& a, const LanePair& b) { return {a.v * b.v}; }
};
#endif

/// Two 3-vectors, component by component.
template <typename Scalar>
struct PairVector3 {
  using Pair = LanePair<Scalar>;
  Pair x;
  Pair y;
  Pair z;

  /// From a 2×3 storage matrix (column k = component k of both vectors).
  static EIGEN_ALWAYS_INLINE PairVector3 load(const LanePairStorage<Scalar, 3>& m) {
    const Scalar* data = m.data();
    return {Pair::load(data), Pair::load(data + 2), Pair::load(data + 4)};
  }
  EIGEN_ALWAYS_INLINE void store(LanePairStorage<Scalar, 3>& m) const {
    Scalar* data = m.data();
    x.store(data);
    y.store(data + 2);
    z.store(data + 4);
  }
  EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 1> low() const {
    return Eigen::Matrix<Scalar, 3, 1>(x.low(), y.low(), z.low());
  }
  EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 1> high() const {
    return Eigen::Matrix<Scalar, 3, 1>(x.high(), y.high(), z.high());
  }
  /// (lo, hi) from two 3-vectors.
  static EIGEN_ALWAYS_INLINE PairVector3 lanes(const Eigen::Matrix<Scalar, 3, 1>& lo,
                                               const Eigen::Matrix<Scalar, 3, 1>& hi) {
    return {Pair::lanes(lo(0), hi(0)), Pair::lanes(lo(1), hi(1)), Pair::lanes(lo(2), hi(2))};
  }
  friend EIGEN_ALWAYS_INLINE PairVector3 operator+(const PairVector3& a, const PairVector3& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
  }
  friend EIGEN_ALWAYS_INLINE PairVector3 operator-(const PairVector3& a, const PairVector3& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
  }
  /// k (both vectors) for one scalar k.
  friend EIGEN_ALWAYS_INLINE PairVector3 operator*(const Scalar& k, const PairVector3& a) {
    const Pair both_k = Pair::both(k);
    return {both_k * a.x, both_k * a.y, both_k * a.z};
  }
  EIGEN_ALWAYS_INLINE void addTo(LanePairStorage<Scalar, 3>& m) const {
    Scalar* data = m.data();
    (Pair::load(data) + x).store(data);
    (Pair::load(data + 2) + y).store(data + 2);
    (Pair::load(data + 4) + z).store(data + 4);
  }
};

/// r × (both vectors) for one 3-vector r.
template <typename Scalar>
EIGEN_ALWAYS_INLINE PairVector3<Scalar> vcross(const Eigen::Matrix<Scalar, 3, 1>& r, const PairVector3<Scalar>& b) {
  using Pair = LanePair<Scalar>;
  const Pair r0 = Pair::both(r(0));
  const Pair r1 = Pair::both(r(1));
  const Pair r2 = Pair::both(r(2));
  return {r1 * b.z - r2 * b.y, r2 * b.x - r0 * b.z, r0 * b.y - r1 * b.x};
}

/// J (both vectors) for one symmetric J (SymmetricMatrix3::operator* lane by lane).
template <typename Scalar>
EIGEN_ALWAYS_INLINE PairVector3<Scalar> times(const SymmetricMatrix3<Scalar>& j, const PairVector3<Scalar>& v) {
  using Pair = LanePair<Scalar>;
  const Pair xx = Pair::both(j.xx);
  const Pair yy = Pair::both(j.yy);
  const Pair zz = Pair::both(j.zz);
  const Pair xy = Pair::both(j.xy);
  const Pair xz = Pair::both(j.xz);
  const Pair yz = Pair::both(j.yz);
  return {xx * v.x + xy * v.y + xz * v.z, xy * v.x + yy * v.y + yz * v.z, xz * v.x + yz * v.y + zz * v.z};
}

template <typename Scalar>
EIGEN_ALWAYS_INLINE void addTo(PairVector3<Scalar>& target, const PairVector3<Scalar>& x) {
  target.x = target.x + x.x;
  target.y = target.y + x.y;
  target.z = target.z + x.z;
}

/// Two symmetric 3×3 matrices, entry by entry (SymmetricMatrix3's order).
template <typename Scalar>
struct PairSymmetric3 {
  using Pair = LanePair<Scalar>;
  Pair xx;
  Pair yy;
  Pair zz;
  Pair xy;
  Pair xz;
  Pair yz;

  /// From a 2×6 storage matrix (columns xx, yy, zz, xy, xz, yz).
  static EIGEN_ALWAYS_INLINE PairSymmetric3 load(const LanePairStorage<Scalar, 6>& m) {
    const Scalar* data = m.data();
    return {Pair::load(data),     Pair::load(data + 2), Pair::load(data + 4),
            Pair::load(data + 6), Pair::load(data + 8), Pair::load(data + 10)};
  }
  EIGEN_ALWAYS_INLINE void addTo(LanePairStorage<Scalar, 6>& m) const {
    Scalar* data = m.data();
    (Pair::load(data) + xx).store(data);
    (Pair::load(data + 2) + yy).store(data + 2);
    (Pair::load(data + 4) + zz).store(data + 4);
    (Pair::load(data + 6) + xy).store(data + 6);
    (Pair::load(data + 8) + xz).store(data + 8);
    (Pair::load(data + 10) + yz).store(data + 10);
  }
  EIGEN_ALWAYS_INLINE SymmetricMatrix3<Scalar> low() const {
    return {xx.low(), yy.low(), zz.low(), xy.low(), xz.low(), yz.low()};
  }
  EIGEN_ALWAYS_INLINE SymmetricMatrix3<Scalar> high() const {
    return {xx.high(), yy.high(), zz.high(), xy.high(), xz.high(), yz.high()};
  }
  static EIGEN_ALWAYS_INLINE PairSymmetric3 fromLanes(const SymmetricMatrix3<Scalar>& lo,
                                                      const SymmetricMatrix3<Scalar>& hi) {
    return {Pair::lanes(lo.xx, hi.xx), Pair::lanes(lo.yy, hi.yy), Pair::lanes(lo.zz, hi.zz),
            Pair::lanes(lo.xy, hi.xy), Pair::lanes(lo.xz, hi.xz), Pair::lanes(lo.yz, hi.yz)};
  }

  /// SymmetricMatrix3::rotatedAboutZ in both lanes.
  EIGEN_ALWAYS_INLINE PairSymmetric3 rotatedAboutZ(const Pair& c, const Pair& s, const Pair& c2,
                                                   const Pair& s2) const {
    const Pair half = Pair::both(Scalar(0.5));
    const Pair mean = half * (xx + yy);
    const Pair half_difference = half * (xx - yy);
    const Pair turned = half_difference * c2 - xy * s2;
    return {mean + turned, mean - turned, zz, half_difference * s2 + xy * c2, c * xz - s * yz, s * xz + c * yz};
  }

  /// SymmetricMatrix3::rotatedAboutX in both lanes.
  EIGEN_ALWAYS_INLINE PairSymmetric3 rotatedAboutX(const Pair& c, const Pair& s, const Pair& c2,
                                                   const Pair& s2) const {
    const Pair half = Pair::both(Scalar(0.5));
    const Pair mean = half * (yy + zz);
    const Pair half_difference = half * (yy - zz);
    const Pair turned = half_difference * c2 - yz * s2;
    return {xx, mean + turned, mean - turned, c * xy - s * xz, s * xy + c * xz, half_difference * s2 + yz * c2};
  }

  /// SymmetricMatrix3::shifted(k, r) in both lanes, with a k per lane and one r.
  // Featherstone 2008, eq. (2.63) (parallel-axis theorem), written for the difference of the two points
  EIGEN_ALWAYS_INLINE PairSymmetric3 shifted(const PairVector3<Scalar>& k, const Eigen::Matrix<Scalar, 3, 1>& r) const {
    const Pair r0 = Pair::both(r(0));
    const Pair r1 = Pair::both(r(1));
    const Pair r2 = Pair::both(r(2));
    const Pair kr = k.x * r0 + k.y * r1 + k.z * r2;
    const Pair two_kr = kr + kr;
    const Pair k0r0 = k.x * r0;
    const Pair k1r1 = k.y * r1;
    const Pair k2r2 = k.z * r2;
    return {xx + (two_kr - (k0r0 + k0r0)), yy + (two_kr - (k1r1 + k1r1)), zz + (two_kr - (k2r2 + k2r2)),
            xy - (k.x * r1 + r0 * k.y),    xz - (k.x * r2 + r0 * k.z),    yz - (k.y * r2 + r1 * k.z)};
  }
};

/// intoParent (frame_rotation.hpp) for both vectors: P Rz(θ) y, given the pairs (cos θ, cos θ), (sin θ, sin θ).
template <AxisInParent kAxis, typename Scalar>
EIGEN_ALWAYS_INLINE PairVector3<Scalar> intoParent(const DynamicsFrame<Scalar>& frame, const LanePair<Scalar>& c,
                                                   const LanePair<Scalar>& s, const PairVector3<Scalar>& y) {
  using Pair = LanePair<Scalar>;
  PairVector3<Scalar> j{c * y.x - s * y.y, s * y.x + c * y.y, y.z};
  constexpr AxisInParent kPermutation = permutationOf(kAxis);
  if constexpr (isTilted(kAxis)) {
    const Pair tc = Pair::both(frame.tilt_cos);
    const Pair ts = Pair::both(frame.tilt_sin);
    j = PairVector3<Scalar>{j.x, tc * j.y - ts * j.z, ts * j.y + tc * j.z};
  }
  if constexpr (kPermutation == AxisInParent::Z) {
    return j;
  } else if constexpr (kPermutation == AxisInParent::X) {
    return {j.z, j.x, j.y};
  } else if constexpr (kPermutation == AxisInParent::Y) {
    return {j.y, j.z, j.x};
  } else {
    const Eigen::Matrix<Scalar, 3, 3>& r = frame.parent_R_frame;
    auto row = [&](int k) {
      return Pair::both(r(k, 0)) * j.x + Pair::both(r(k, 1)) * j.y + Pair::both(r(k, 2)) * j.z;
    };
    return {row(0), row(1), row(2)};
  }
}

/// intoFrame (frame_rotation.hpp) for both vectors: Rz(θ)ᵀ Pᵀ x.
template <AxisInParent kAxis, typename Scalar>
EIGEN_ALWAYS_INLINE PairVector3<Scalar> intoFrame(const DynamicsFrame<Scalar>& frame, const LanePair<Scalar>& c,
                                                  const LanePair<Scalar>& s, const PairVector3<Scalar>& x) {
  using Pair = LanePair<Scalar>;
  constexpr AxisInParent kPermutation = permutationOf(kAxis);
  PairVector3<Scalar> j;
  if constexpr (kPermutation == AxisInParent::Z) {
    j = x;
  } else if constexpr (kPermutation == AxisInParent::X) {
    j = {x.y, x.z, x.x};
  } else if constexpr (kPermutation == AxisInParent::Y) {
    j = {x.z, x.x, x.y};
  } else {
    const Eigen::Matrix<Scalar, 3, 3>& r = frame.parent_R_frame;
    auto column = [&](int k) {
      return Pair::both(r(0, k)) * x.x + Pair::both(r(1, k)) * x.y + Pair::both(r(2, k)) * x.z;
    };
    j = {column(0), column(1), column(2)};
  }
  if constexpr (isTilted(kAxis)) {
    const Pair tc = Pair::both(frame.tilt_cos);
    const Pair ts = Pair::both(frame.tilt_sin);
    j = PairVector3<Scalar>{j.x, tc * j.y + ts * j.z, tc * j.z - ts * j.y};
  }
  return {c * j.x + s * j.y, c * j.y - s * j.x, j.z};
}

/// (cos θ, sin θ, cos 2θ, sin 2θ), each in both lanes.
template <typename Scalar>
struct PairTurn {
  LanePair<Scalar> c;
  LanePair<Scalar> s;
  LanePair<Scalar> c2;
  LanePair<Scalar> s2;
};

/// intoParent (frame_rotation.hpp) for both symmetric matrices: P Rz(θ) M Rz(θ)ᵀ Pᵀ.
template <AxisInParent kAxis, typename Scalar>
EIGEN_ALWAYS_INLINE PairSymmetric3<Scalar> intoParent(const DynamicsFrame<Scalar>& frame, const PairTurn<Scalar>& turn,
                                                      const PairSymmetric3<Scalar>& m) {
  using Pair = LanePair<Scalar>;
  PairSymmetric3<Scalar> t = m.rotatedAboutZ(turn.c, turn.s, turn.c2, turn.s2);
  constexpr AxisInParent kPermutation = permutationOf(kAxis);
  if constexpr (isTilted(kAxis)) {
    t = t.rotatedAboutX(Pair::both(frame.tilt_cos), Pair::both(frame.tilt_sin), Pair::both(frame.tilt_cos2),
                        Pair::both(frame.tilt_sin2));
  }
  if constexpr (kPermutation == AxisInParent::Z) {
    return t;
  } else if constexpr (kPermutation == AxisInParent::X) {
    return {t.zz, t.xx, t.yy, t.xz, t.yz, t.xy};
  } else if constexpr (kPermutation == AxisInParent::Y) {
    return {t.yy, t.zz, t.xx, t.yz, t.xy, t.xz};
  } else {
    // Oblique frames (none on the NAO) lane by lane through the single-matrix rotation.
    return PairSymmetric3<Scalar>::fromLanes(t.low().rotated(frame.parent_R_frame),
                                             t.high().rotated(frame.parent_R_frame));
  }
}

}  // namespace detail
}  // namespace kickdyn
