/// @file wrench_derivative_pass.hpp
/// The two passes behind computeZmpDerivatives: the ground wrench and its 6×n derivatives with respect to every
/// coordinate's angle, rate and acceleration, with the subtree sums kept in each body's dynamics frame; and the
/// ZMP-only variant (zmpDerivativePass), which forms the 2×n ZMP rows from the same columns without the 6×n ones.
///
/// Why dynamics frames (model/dynamics_frame.hpp): there the joint's motion subspace is S = (e_z; 0), so the
/// derivative columns (D1)–(D3) of the kickdyn ZMP-derivative note need no spatial cross product with S and read
/// only a few components of the sums; and a sum moves into the parent's frame with Rz(θ), a permutation (for the 5
/// tilted NAO frames also a constant Rx(β)) and, for the 13 of the NAO's 24 joints not at their parent's origin, a
/// shift. Only the three columns of each joint are turned
/// into the sole frame, with the frame's pose.
///
/// Frames and signs: per body, everything about its dynamics-frame origin in its axes; the root's frame is the sole
/// frame; accelerations include the fictitious base acceleration −g; the result is the ground-on-robot wrench
/// (τ about the sole origin; f) and its columns, in the sole frame (rows τ_x, τ_y, τ_z, f_x, f_y, f_z).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/dynamics/body_frame_newton_euler.hpp"
#include "kickdyn/dynamics/frame_rotation.hpp"
#include "kickdyn/dynamics/ground_wrench.hpp"
#include "kickdyn/dynamics/lane_pair.hpp"
#include "kickdyn/dynamics/zmp.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/spatial/sin_cos.hpp"
#include "kickdyn/spatial/symmetric_matrix3.hpp"
#include "kickdyn/status.hpp"

namespace kickdyn {
namespace detail {

/// R_λ P: the parent's sole-frame axes permuted (and tilted) into the frame's at θ = 0.
template <AxisInParent kAxis, typename Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 3> permutedAxes(const DynamicsFrame<Scalar>& frame,
                                                             const Eigen::Matrix<Scalar, 3, 3>& parent_axes) {
  constexpr AxisInParent kPermutation = permutationOf(kAxis);
  Eigen::Matrix<Scalar, 3, 3> axes;
  if constexpr (kPermutation == AxisInParent::Z) {
    axes = parent_axes;
  } else if constexpr (kPermutation == AxisInParent::X) {
    for (int k = 0; k < 3; ++k) {
      axes(k, 0) = parent_axes(k, 1);
      axes(k, 1) = parent_axes(k, 2);
      axes(k, 2) = parent_axes(k, 0);
    }
  } else if constexpr (kPermutation == AxisInParent::Y) {
    for (int k = 0; k < 3; ++k) {
      axes(k, 0) = parent_axes(k, 2);
      axes(k, 1) = parent_axes(k, 0);
      axes(k, 2) = parent_axes(k, 1);
    }
  } else {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix<Scalar, 3, 1> column =
          times(parent_axes, Eigen::Matrix<Scalar, 3, 1>(frame.parent_R_frame(0, k), frame.parent_R_frame(1, k),
                                                        frame.parent_R_frame(2, k)));
      axes(0, k) = column(0);
      axes(1, k) = column(1);
      axes(2, k) = column(2);
    }
  }
  if constexpr (isTilted(kAxis)) {
    // (A Rx(β)) columns: a_x, c a_y + s a_z, c a_z − s a_y.
    const Scalar& tc = frame.tilt_cos;
    const Scalar& ts = frame.tilt_sin;
    for (int k = 0; k < 3; ++k) {
      const Scalar y = axes(k, 1);
      const Scalar z = axes(k, 2);
      axes(k, 1) = tc * y + ts * z;
      axes(k, 2) = tc * z - ts * y;
    }
  }
  return axes;
}

/// Outward step of body i: the frame's pose in the sole frame and its motion (ω, origin velocity v, ω̇, origin
/// acceleration a); the body's wrench f, n, momentum (L; p) and inertia rate dJ about its origin seed its subtree
/// sums: n = J ω̇ + ω × J ω + h × a, f = m a + ω̇ × h + ω × (ω × h), L = J ω + h × v, p = m v + ω × h (= dh/dt),
/// dJ = [ω×, J] + 2(h·v)·1 − v hᵀ − h vᵀ (h = m c, J about the origin). The motion moves as the lane pairs (ω, ω̇)
/// and (v, a), which cross the joint by the same rotation and meet h in the same cross products.
// Luh, Walker & Paul 1980 (outward recursion); Carpentier & Mansard 2018, Sect. III (İ = v×* I − I v×)
template <typename Scalar>
EIGEN_ALWAYS_INLINE void derivativeOutward(const DynamicsFrame<Scalar>& frame, const BodyFrameState<Scalar>& parent,
                                           BodyFrameState<Scalar>& state, const Scalar& theta_dot,
                                           const Scalar& theta_ddot) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Pair = LanePair<Scalar>;
  using PairVector = PairVector3<Scalar>;
  const Scalar c = state.cos_theta;
  const Scalar s = state.sin_theta;
  const PairVector parent_angular = PairVector::load(parent.angular_motion);
  PairVector linear = PairVector::load(parent.linear_motion);
  Vector3 sole_p = parent.sole_p_frame;
  // −0 + y = y and −0 − x = −x for every y, x (also ±0): lanes(−0, y) leaves lane 0 exactly as it is.
  const Scalar negative_zero(-0.0);
  // The origin r is fixed in the parent: velocity v + ω×r, acceleration a + ω̇×r + ω×(ω×r); ω×r = −(r×ω) exactly.
  if (!frame.at_parent_origin) {
    const Vector3& r = frame.parent_p_frame;
    const PairVector r_cross = vcross(r, parent_angular);
    const Vector3 parent_omega = parent_angular.low();
    const Vector3 omega_r = vscale(Scalar(-1), r_cross.low());
    const Vector3 centripetal = vcross(parent_omega, omega_r);
    linear = linear + (PairVector::lanes(Vector3::Constant(negative_zero), centripetal) - r_cross);
    addTo(sole_p, times(parent.sole_R_frame, r));
  }
  const Pair pair_c = Pair::both(c);
  const Pair pair_s = Pair::both(s);
  // Only the joint crossing depends on the frame's AxisInParent: dispatching just that keeps one copy of the rest
  // (the pass stays small in the instruction cache).
  PairVector angular;
  withAxis(frame.axis_in_parent, [&](auto axis) {
    constexpr AxisInParent kAxis = decltype(axis)::value;
    angular = intoFrame<kAxis>(frame, pair_c, pair_s, parent_angular);
    linear = intoFrame<kAxis>(frame, pair_c, pair_s, linear);
    // The pose is written here, from a local: a Matrix3 assigned to a captured one is copied with `rep movs`
    // (GCC -O2), which is slow to start.
    const Matrix3 axes = permutedAxes<kAxis>(frame, parent.sole_R_frame);
    for (int k = 0; k < 3; ++k) {
      state.sole_R_frame(k, 0) = c * axes(k, 0) + s * axes(k, 1);
      state.sole_R_frame(k, 1) = c * axes(k, 1) - s * axes(k, 0);
      state.sole_R_frame(k, 2) = axes(k, 2);
    }
  });
  // The joint's rate and acceleration: ω_z += θ̇; ω̇ += (ω_y θ̇, −ω_x θ̇, θ̈).
  const Scalar zero(0);
  angular.x = angular.x + Pair::lanes(negative_zero, angular.y.low() * theta_dot);
  angular.y = angular.y - Pair::lanes(zero, angular.x.low() * theta_dot);
  angular.z = angular.z + Pair::lanes(theta_dot, theta_ddot);
  angular.store(state.angular_motion);
  linear.store(state.linear_motion);
  const Vector3 omega = angular.low();
  const Vector3 v = linear.low();

  const Scalar m = frame.mass;
  const Vector3& h = frame.first_moment;
  const SymmetricMatrix3<Scalar>& j = frame.rotational_inertia;
  // h × (ω, ω̇) = −(ω × h, ω̇ × h) and h × (v, a), each once for both lanes.
  const PairVector h_cross_angular = vcross(h, angular);
  const PairVector h_cross_linear = vcross(h, linear);
  const Vector3 omega_h = vscale(Scalar(-1), h_cross_angular.low());
  const PairVector inertia_times_angular = times(j, angular);  // (J ω, J ω̇)
  const Vector3 spin = inertia_times_angular.low();
  // (p, f) = m (v, a) + (ω × h, ω̇ × h) + (0, ω × (ω × h)); (L, n) = (J ω, J ω̇ + ω × J ω) + h × (v, a).
  const PairVector momentum_and_force =
      PairVector::lanes(Vector3::Constant(negative_zero), vcross(omega, omega_h)) + (m * linear - h_cross_angular);
  const PairVector angular_momentum_and_moment =
      PairVector::lanes(spin, vadd(inertia_times_angular.high(), vcross(omega, spin))) + h_cross_linear;
  // [ω×, J] entry by entry (its diagonal is 2(ω×J)_aa), then the terms in v.
  const Scalar t1 = omega(1) * j.xz;
  const Scalar t2 = omega(2) * j.xy;
  const Scalar t3 = omega(0) * j.yz;
  const Scalar hv = vdot(h, v);
  const Scalar two(2);
  LanePairStorage<Scalar, 6>& inertia_and_rate = state.subtree_rotational_inertia_and_rate;
  inertia_and_rate(1, 0) = two * (t1 - t2 + hv - v(0) * h(0));
  inertia_and_rate(1, 1) = two * (t2 - t3 + hv - v(1) * h(1));
  inertia_and_rate(1, 2) = two * (t3 - t1 + hv - v(2) * h(2));
  inertia_and_rate(1, 3) =
      omega(2) * (j.xx - j.yy) + omega(1) * j.yz - omega(0) * j.xz - (v(0) * h(1) + h(0) * v(1));
  inertia_and_rate(1, 4) =
      omega(1) * (j.zz - j.xx) - omega(2) * j.yz + omega(0) * j.xy - (v(0) * h(2) + h(0) * v(2));
  inertia_and_rate(1, 5) =
      omega(0) * (j.yy - j.zz) + omega(2) * j.xz - omega(1) * j.xy - (v(1) * h(2) + h(1) * v(2));
  inertia_and_rate(0, 0) = j.xx;
  inertia_and_rate(0, 1) = j.yy;
  inertia_and_rate(0, 2) = j.zz;
  inertia_and_rate(0, 3) = j.xy;
  inertia_and_rate(0, 4) = j.xz;
  inertia_and_rate(0, 5) = j.yz;
  state.sole_p_frame = sole_p;
  momentum_and_force.store(state.subtree_linear_momentum_and_force);
  angular_momentum_and_moment.store(state.subtree_angular_momentum_and_moment);
  state.subtree_first_moment = h;
}

/// Writes (sole_R n + sole_p × sole_R f; sole_R f), scaled by k, into a 6-row column: assigned or added.
template <typename Scalar, typename Column>
EIGEN_ALWAYS_INLINE void writeSoleColumn(const Eigen::Matrix<Scalar, 3, 3>& scaled_axes,
                                         const Eigen::Matrix<Scalar, 3, 1>& sole_p,
                                         const Eigen::Matrix<Scalar, 3, 1>& n, const Eigen::Matrix<Scalar, 3, 1>& f,
                                         bool assign, Column&& column) {
  const Eigen::Matrix<Scalar, 3, 1> sole_f = times(scaled_axes, f);
  const Eigen::Matrix<Scalar, 3, 1> sole_n = vadd(times(scaled_axes, n), vcross(sole_p, sole_f));
  for (int k = 0; k < 3; ++k) {
    if (assign) {
      column(k) = sole_n(k);
      column(k + 3) = sole_f(k);
    } else {
      column(k) += sole_n(k);
      column(k + 3) += sole_f(k);
    }
  }
}

/// Lane 0 or 1 of a pair of 3-vectors.
template <int kLane, typename Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 1> pairLane(const LanePairStorage<Scalar, 3>& m) {
  return Eigen::Matrix<Scalar, 3, 1>(m(kLane, 0), m(kLane, 1), m(kLane, 2));
}

/// The subtree's rotational inertia (lane 0 of the pairs) and its rate (lane 1).
template <typename Scalar>
EIGEN_ALWAYS_INLINE SymmetricMatrix3<Scalar> subtreeInertia(const BodyFrameState<Scalar>& state) {
  const LanePairStorage<Scalar, 6>& m = state.subtree_rotational_inertia_and_rate;
  return {m(0, 0), m(0, 1), m(0, 2), m(0, 3), m(0, 4), m(0, 5)};
}

template <typename Scalar>
EIGEN_ALWAYS_INLINE SymmetricMatrix3<Scalar> subtreeInertiaRate(const BodyFrameState<Scalar>& state) {
  const LanePairStorage<Scalar, 6>& m = state.subtree_rotational_inertia_and_rate;
  return {m(1, 0), m(1, 1), m(1, 2), m(1, 3), m(1, 4), m(1, 5)};
}

/// d × (x, y, 0)
template <typename Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 1> crossWithPlanar(const Eigen::Matrix<Scalar, 3, 1>& d, const Scalar& x,
                                                                const Scalar& y) {
  return Eigen::Matrix<Scalar, 3, 1>(-d(2) * y, d(2) * x, d(0) * y - d(1) * x);
}

/// Where frameColumns puts the θ̇ and θ columns: the members of a FrameColumns, or the ZMP-only pass's lane pairs
/// (row 0 ∂/∂θ, row 1 ∂/∂θ̇; columns n, f) directly, without a FrameColumns in memory between.
template <typename Scalar>
EIGEN_ALWAYS_INLINE void setRateAndAngleColumns(FrameColumns<Scalar>& columns, const Eigen::Matrix<Scalar, 3, 1>& dqd_n,
                                                const Eigen::Matrix<Scalar, 3, 1>& dqd_f,
                                                const Eigen::Matrix<Scalar, 3, 1>& dq_n,
                                                const Eigen::Matrix<Scalar, 3, 1>& dq_f) {
  columns.dqd_n = dqd_n;
  columns.dqd_f = dqd_f;
  columns.dq_n = dq_n;
  columns.dq_f = dq_f;
}

template <typename Scalar>
EIGEN_ALWAYS_INLINE void setRateAndAngleColumns(LanePairStorage<Scalar, 6>& pairs,
                                                const Eigen::Matrix<Scalar, 3, 1>& dqd_n,
                                                const Eigen::Matrix<Scalar, 3, 1>& dqd_f,
                                                const Eigen::Matrix<Scalar, 3, 1>& dq_n,
                                                const Eigen::Matrix<Scalar, 3, 1>& dq_f) {
  for (int k = 0; k < 3; ++k) {
    pairs(0, k) = dq_n(k);
    pairs(1, k) = dqd_n(k);
    pairs(0, k + 3) = dq_f(k);
    pairs(1, k + 3) = dqd_f(k);
  }
}

/// The columns of body j, its subtree sums complete (S = e_z, u = S × v_j):
///   ∂W/∂θ̈ = I^c S,   ∂W/∂θ̇ = İ^c S − 2 I^c u + S ×* h^c,
///   ∂W/∂θ = S ×* F − I^c (S × a_j − u × v_j) − u ×* h^c − İ^c u,
/// written out for S = e_z (with ḣ^c = p^c, the subtree's linear momentum), in the dynamics frame. Without
/// kAccelerationColumn the (D1) column is left as it is (the ZMP-only pass reads it from the subtree sums).
// kickdyn ZMP-derivative note, eqs. (D1)–(D3)
template <bool kAccelerationColumn = true, typename Scalar, typename Columns>
EIGEN_ALWAYS_INLINE void frameColumns(const DynamicsFrame<Scalar>& frame, const BodyFrameState<Scalar>& state,
                                      Columns& columns) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const Vector3 w = pairLane<0>(state.angular_motion);
  const Vector3 v = pairLane<0>(state.linear_motion);
  const Vector3 w_dot = pairLane<1>(state.angular_motion);
  const Vector3 a = pairLane<1>(state.linear_motion);
  const Scalar m = frame.subtree_mass;
  const Vector3& h = state.subtree_first_moment;
  const SymmetricMatrix3<Scalar> j = subtreeInertia(state);
  const SymmetricMatrix3<Scalar> rate = subtreeInertiaRate(state);
  const Vector3 l = pairLane<0>(state.subtree_angular_momentum_and_moment);
  const Vector3 p = pairLane<0>(state.subtree_linear_momentum_and_force);
  const Vector3 n = pairLane<1>(state.subtree_angular_momentum_and_moment);
  const Vector3 f = pairLane<1>(state.subtree_linear_momentum_and_force);
  const Scalar two(2);

  // (D1): I^c e_z = (J e_z; −h × e_z).
  if constexpr (kAccelerationColumn) {
    columns.dqdd_n = Vector3(j.xz, j.yz, j.zz);
    columns.dqdd_f = Vector3(-h(1), h(0), Scalar(0));
  }
  // (D2) with u = (u_ω; u_v) = (−ω_y, ω_x, 0; −v_y, v_x, 0): I^c u = (J u_ω + h × u_v; m u_v − h × u_ω).
  const Vector3 iu_n(-j.xx * w(1) + j.xy * w(0) - h(2) * v(0), -j.xy * w(1) + j.yy * w(0) - h(2) * v(1),
                     -j.xz * w(1) + j.yz * w(0) + h(0) * v(0) + h(1) * v(1));
  const Vector3 iu_f(h(2) * w(0) - m * v(1), h(2) * w(1) + m * v(0), -(h(0) * w(0) + h(1) * w(1)));
  // Expressions into locals first: GCC -O2 leaves Eigen's assignment of an expression to a member as a call here.
  const Vector3 dqd_n = vsub(Vector3(rate.xz - l(1), rate.yz + l(0), rate.zz), vscale(two, iu_n));
  const Vector3 dqd_f = vscale(two, vsub(Vector3(-p(1), p(0), Scalar(0)), iu_f));
  // (D3): the base change b = S × a_j − u × v_j (spatial acceleration a_j = (ω̇; a − ω × v)), then
  // u ×* h^c + İ^c u = (u_ω × L + dJ u_ω; 2 u_ω × p).
  const Vector3 b_w(-w_dot(1) - w(0) * w(2), w_dot(0) - w(1) * w(2), w(0) * w(0) + w(1) * w(1));
  const Vector3 b_v(-a(1) - two * w(0) * v(2), a(0) - two * w(1) * v(2), two * (w(0) * v(0) + w(1) * v(1)));
  const Vector3 ib_n = vadd(j * b_w, vcross(h, b_v));
  const Vector3 ib_f = vsub(vscale(m, b_v), vcross(h, b_w));
  const Vector3 bias_n(w(0) * l(2) - rate.xx * w(1) + rate.xy * w(0), w(1) * l(2) - rate.xy * w(1) + rate.yy * w(0),
                       -(w(1) * l(1) + w(0) * l(0)) - rate.xz * w(1) + rate.yz * w(0));
  const Vector3 bias_f(two * w(0) * p(2), two * w(1) * p(2), -two * (w(1) * p(1) + w(0) * p(0)));
  const Vector3 dq_n = vsub(vsub(Vector3(-n(1), n(0), Scalar(0)), ib_n), bias_n);
  const Vector3 dq_f = vsub(vsub(Vector3(-f(1), f(0), Scalar(0)), ib_f), bias_f);
  setRateAndAngleColumns(columns, dqd_n, dqd_f, dq_n, dq_f);
}

/// The subtree sums of body j moved into the parent's frame and added to its own: forces and momenta turn and gain
/// r × (·); J moves to the parent's origin with k = h + m r/2, dJ with k = ḣ = p. The pairs (p, f), (L, n) and
/// (J, dJ) undergo the same rotations, cross products and shifts, so each is done once for both lanes.
// kickdyn ZMP-derivative note, Sect. 4 (backward pass)
template <typename Scalar>
EIGEN_ALWAYS_INLINE void addSumsToParent(const DynamicsFrame<Scalar>& frame, const BodyFrameState<Scalar>& state,
                                         BodyFrameState<Scalar>& parent) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Pair = LanePair<Scalar>;
  const Scalar c = state.cos_theta;
  const Scalar s = state.sin_theta;
  const Pair pair_c = Pair::both(c);
  const Pair pair_s = Pair::both(s);
  // As in derivativeOutward, only the rotations into the parent's frame are dispatched on the AxisInParent.
  using PairVector = PairVector3<Scalar>;
  PairVector momentum_and_force;
  PairVector angular_momentum_and_moment;
  withAxis(frame.axis_in_parent, [&](auto axis) {
    constexpr AxisInParent kAxis = decltype(axis)::value;
    momentum_and_force =
        intoParent<kAxis>(frame, pair_c, pair_s, PairVector::load(state.subtree_linear_momentum_and_force));
    angular_momentum_and_moment =
        intoParent<kAxis>(frame, pair_c, pair_s, PairVector::load(state.subtree_angular_momentum_and_moment));
  });
  // n gains r × f, L gains r × p.
  if (!frame.at_parent_origin) {
    addTo(angular_momentum_and_moment, vcross(frame.parent_p_frame, momentum_and_force));
  }
  momentum_and_force.addTo(parent.subtree_linear_momentum_and_force);
  angular_momentum_and_moment.addTo(parent.subtree_angular_momentum_and_moment);
  if (frame.parent == 0) {
    return;  // the root keeps only the wrench (and the momenta, unread)
  }
  const Scalar two(2);
  const PairTurn<Scalar> turn{pair_c, pair_s, Pair::both(c * c - s * s), Pair::both(two * c * s)};
  Vector3 parent_h;
  PairSymmetric3<Scalar> inertia_and_rate;
  withAxis(frame.axis_in_parent, [&](auto axis) {
    constexpr AxisInParent kAxis = decltype(axis)::value;
    parent_h = intoParent<kAxis>(frame, c, s, state.subtree_first_moment);
    inertia_and_rate =
        intoParent<kAxis>(frame, turn, PairSymmetric3<Scalar>::load(state.subtree_rotational_inertia_and_rate));
  });
  if (!frame.at_parent_origin) {
    const Vector3& r = frame.parent_p_frame;
    const Vector3 half_mass_r = vscale(Scalar(Scalar(0.5) * frame.subtree_mass), r);
    const Vector3 k = vadd(parent_h, half_mass_r);
    const PairVector3<Scalar> k_and_p{Pair::lanes(k(0), momentum_and_force.x.low()),
                                      Pair::lanes(k(1), momentum_and_force.y.low()),
                                      Pair::lanes(k(2), momentum_and_force.z.low())};
    inertia_and_rate = inertia_and_rate.shifted(k_and_p, r);
    parent_h = vadd(k, half_mass_r);
  }
  addTo(parent.subtree_first_moment, parent_h);
  inertia_and_rate.addTo(parent.subtree_rotational_inertia_and_rate);
}

/// Inward step of body j for the full 6×n derivatives: its columns turned into the sole frame with the frame's pose
/// (assigned or added), then its sums moved into the parent.
template <typename Scalar, typename Jacobian>
EIGEN_ALWAYS_INLINE void derivativeInward(const DynamicsFrame<Scalar>& frame, const BodyFrameState<Scalar>& state,
                                          BodyFrameState<Scalar>& parent, Jacobian& dwrench_dq,
                                          Jacobian& dwrench_dqd, Jacobian& dwrench_dqdd) {
  FrameColumns<Scalar> columns;
  frameColumns(frame, state, columns);
  Eigen::Matrix<Scalar, 3, 3> scaled_axes;
  for (int k = 0; k < 9; ++k) {
    scaled_axes(k) = frame.multiplier * state.sole_R_frame(k);
  }
  const Eigen::Matrix<Scalar, 3, 1>& sole_p = state.sole_p_frame;
  const bool assign = frame.assigns_columns;
  writeSoleColumn(scaled_axes, sole_p, columns.dqdd_n, columns.dqdd_f, assign, dwrench_dqdd.col(frame.coordinate));
  writeSoleColumn(scaled_axes, sole_p, columns.dqd_n, columns.dqd_f, assign, dwrench_dqd.col(frame.coordinate));
  writeSoleColumn(scaled_axes, sole_p, columns.dq_n, columns.dq_f, assign, dwrench_dq.col(frame.coordinate));
  addSumsToParent(frame, state, parent);
}

/// The outward pass: every body's motion, pose, wrench and the seeds of its subtree sums (the root's: its weight).
// Luh, Walker & Paul 1980 (outward recursion); kickdyn ZMP-derivative note, Sect. 4 (forward pass)
template <typename Scalar>
EIGEN_ALWAYS_INLINE void derivativeOutwardPass(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                               const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& qd,
                                               const ConstVectorRef<Scalar>& qdd,
                                               const Eigen::Matrix<Scalar, 3, 1>& gravity) {
  auto& states = workspace.body_frame;
  BodyFrameState<Scalar>& root = states[0];
  // The root (the sole) does not move; its acceleration is the fictitious −g, its wrench its weight (lane 1 of the
  // pairs), its momenta (lane 0) zero.
  root.angular_motion.setZero();
  root.linear_motion.row(0).setZero();
  root.linear_motion.row(1) = -gravity.transpose();
  root.sole_R_frame.setIdentity();
  root.sole_p_frame.setZero();
  const SpatialInertia<Scalar>& root_inertia = model.rootInertia();
  const Eigen::Matrix<Scalar, 3, 1> root_force = -root_inertia.mass * gravity;
  const Eigen::Matrix<Scalar, 3, 1> root_moment = -root_inertia.first_moment.cross(gravity);
  root.subtree_linear_momentum_and_force.row(0).setZero();
  root.subtree_linear_momentum_and_force.row(1) = root_force.transpose();
  root.subtree_angular_momentum_and_moment.row(0).setZero();
  root.subtree_angular_momentum_and_moment.row(1) = root_moment.transpose();

  const Eigen::Index count = model.numBodies();
  storeJointSinCos(states, count, [&](Eigen::Index i) {
    const DynamicsFrame<Scalar>& frame = model.dynamicsFrame(i);
    return Scalar(frame.multiplier * q(frame.coordinate) + frame.offset);
  });
  for (Eigen::Index i = 1; i < count; ++i) {
    const DynamicsFrame<Scalar>& frame = model.dynamicsFrame(i);
    BodyFrameState<Scalar>& state = states[static_cast<std::size_t>(i)];
    const Scalar theta_dot = frame.multiplier * qd(frame.coordinate);
    const Scalar theta_ddot = frame.multiplier * qdd(frame.coordinate);
    const BodyFrameState<Scalar>& parent = states[static_cast<std::size_t>(frame.parent)];
    derivativeOutward(frame, parent, state, theta_dot, theta_ddot);
  }
}

/// Fills dwrench_* (6×n, sole frame) and returns the ground wrench (τ; f) in `moment`, `force`. Uses
/// workspace.body_frame; every column is assigned (no zeroing needed).
// kickdyn ZMP-derivative note, Sect. 4 (one forward and one backward pass)
template <typename Scalar, typename Jacobian>
KICKDYN_FLATTEN void wrenchDerivativePass(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                          const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& qd,
                                          const ConstVectorRef<Scalar>& qdd,
                                          const Eigen::Matrix<Scalar, 3, 1>& gravity, Jacobian& dwrench_dq,
                                          Jacobian& dwrench_dqd, Jacobian& dwrench_dqdd,
                                          Eigen::Matrix<Scalar, 3, 1>& moment,
                                          Eigen::Matrix<Scalar, 3, 1>& force) noexcept {
  derivativeOutwardPass(model, workspace, q, qd, qdd, gravity);
  auto& states = workspace.body_frame;
  for (Eigen::Index i = model.numBodies() - 1; i >= 1; --i) {
    const DynamicsFrame<Scalar>& frame = model.dynamicsFrame(i);
    const BodyFrameState<Scalar>& state = states[static_cast<std::size_t>(i)];
    BodyFrameState<Scalar>& parent = states[static_cast<std::size_t>(frame.parent)];
    derivativeInward(frame, state, parent, dwrench_dq, dwrench_dqd, dwrench_dqdd);
  }
  moment = pairLane<1>(states[0].subtree_angular_momentum_and_moment);
  force = pairLane<1>(states[0].subtree_linear_momentum_and_force);
}

/// The ZMP and its 2×n derivatives without the 6×n wrench derivatives: the backward pass keeps each joint's three
/// columns in its dynamics frame, and once the wrench (hence the ZMP z and f_z) is known, each column's ZMP rows are
/// ∂p_x = −τ^z_y / f_z, ∂p_y = τ^z_x / f_z with τ^z = R (n − d × f) the column's moment about z (d = Rᵀ(z − p)
/// is z in the frame) — the quotient rule of eq. (10) for a moment about the ZMP instead of the sole origin.
/// Returns the status of the ZMP; without ground contact the wrench is valid and the ZMP and dzmp_* are NaN.
// Wenk & Röfer 2014, eqs. (9), (10); kickdyn ZMP-derivative note, Sects. 4, 5
template <typename Scalar, typename ZmpJacobian>
KICKDYN_FLATTEN Status zmpDerivativePass(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                         const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& qd,
                                         const ConstVectorRef<Scalar>& qdd,
                                         const Eigen::Matrix<Scalar, 3, 1>& gravity,
                                         const Scalar& min_vertical_force, GroundWrench<Scalar>& wrench,
                                         Eigen::Matrix<Scalar, 2, 1>& zmp, ZmpJacobian& dzmp_dq,
                                         ZmpJacobian& dzmp_dqd, ZmpJacobian& dzmp_dqdd) noexcept {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Pair = LanePair<Scalar>;
  derivativeOutwardPass(model, workspace, q, qd, qdd, gravity);
  auto& states = workspace.body_frame;
  const Eigen::Index count = model.numBodies();
  for (Eigen::Index i = count - 1; i >= 1; --i) {
    const DynamicsFrame<Scalar>& frame = model.dynamicsFrame(i);
    BodyFrameState<Scalar>& state = states[static_cast<std::size_t>(i)];
    BodyFrameState<Scalar>& parent = states[static_cast<std::size_t>(frame.parent)];
    frameColumns<false>(frame, state, state.angle_and_rate_columns);
    addSumsToParent(frame, state, parent);
  }
  wrench.moment = pairLane<1>(states[0].subtree_angular_momentum_and_moment);
  wrench.force = pairLane<1>(states[0].subtree_linear_momentum_and_force);
  const Status status = zmpFromWrench(wrench, min_vertical_force, zmp);
  if (status != Status::Ok) {
    dzmp_dq.setConstant(quietNaN<Scalar>());
    dzmp_dqd.setConstant(quietNaN<Scalar>());
    dzmp_dqdd.setConstant(quietNaN<Scalar>());
    return status;
  }
  const Scalar inverse_fz = Scalar(1) / wrench.force(2);
  for (Eigen::Index i = count - 1; i >= 1; --i) {
    const DynamicsFrame<Scalar>& frame = model.dynamicsFrame(i);
    const BodyFrameState<Scalar>& state = states[static_cast<std::size_t>(i)];
    const Eigen::Matrix<Scalar, 3, 3>& axes = state.sole_R_frame;
    const Vector3 d = timesTransposed(axes, Vector3(zmp(0) - state.sole_p_frame(0), zmp(1) - state.sole_p_frame(1),
                                                    -state.sole_p_frame(2)));
    // Rows 0 and 1 of R, scaled by the chain-rule multiplier and ±1/f_z.
    const Scalar scale = frame.multiplier * inverse_fz;
    const Vector3 x_row(scale * axes(0, 0), scale * axes(0, 1), scale * axes(0, 2));
    const Vector3 y_row(-scale * axes(1, 0), -scale * axes(1, 1), -scale * axes(1, 2));
    // The θ and θ̇ columns as lane pairs: their moments about z and ZMP rows in one pass for both.
    const Scalar* stored = state.angle_and_rate_columns.data();
    const PairVector3<Scalar> column_n{Pair::load(stored), Pair::load(stored + 2), Pair::load(stored + 4)};
    const PairVector3<Scalar> column_f{Pair::load(stored + 6), Pair::load(stored + 8), Pair::load(stored + 10)};
    const PairVector3<Scalar> cross_d = vcross(d, column_f);
    const PairVector3<Scalar> moment{column_n.x - cross_d.x, column_n.y - cross_d.y, column_n.z - cross_d.z};
    const Pair y_rows = Pair::both(y_row(0)) * moment.x + Pair::both(y_row(1)) * moment.y +
                        Pair::both(y_row(2)) * moment.z;
    const Pair x_rows = Pair::both(x_row(0)) * moment.x + Pair::both(x_row(1)) * moment.y +
                        Pair::both(x_row(2)) * moment.z;
    // (D1) = (J e_z; −h × e_z) from the subtree sums; its force has no z component.
    const Vector3& h = state.subtree_first_moment;
    const SymmetricMatrix3<Scalar> j = subtreeInertia(state);
    const Vector3 dqdd_moment = vsub(Vector3(j.xz, j.yz, j.zz), crossWithPlanar(d, -h(1), h(0)));
    const Eigen::Index col = frame.coordinate;
    if (frame.assigns_columns) {
      dzmp_dq(0, col) = y_rows.low();
      dzmp_dq(1, col) = x_rows.low();
      dzmp_dqd(0, col) = y_rows.high();
      dzmp_dqd(1, col) = x_rows.high();
      dzmp_dqdd(0, col) = vdot(y_row, dqdd_moment);
      dzmp_dqdd(1, col) = vdot(x_row, dqdd_moment);
    } else {
      dzmp_dq(0, col) += y_rows.low();
      dzmp_dq(1, col) += x_rows.low();
      dzmp_dqd(0, col) += y_rows.high();
      dzmp_dqd(1, col) += x_rows.high();
      dzmp_dqdd(0, col) += vdot(y_row, dqdd_moment);
      dzmp_dqdd(1, col) += vdot(x_row, dqdd_moment);
    }
  }
  return Status::Ok;
}

}  // namespace detail
}  // namespace kickdyn
