/// @file wrench_derivative_pass.hpp
/// The two passes behind computeZmpDerivatives: the ground wrench and its 6×n derivatives with respect to every
/// coordinate's angle, rate and acceleration, with the subtree sums kept in each body's dynamics frame.
///
/// Why dynamics frames (model/dynamics_frame.hpp): there the joint's motion subspace is S = (e_z; 0), so the
/// derivative columns (D1)–(D3) of the kickdyn ZMP-derivative note need no spatial cross product with S and read
/// only a few components of the sums; and a sum moves into the parent's frame with Rz(θ), a permutation and, for the
/// 13 of the NAO's 24 joints not at their parent's origin, a shift. Only the three columns of each joint are turned
/// into the sole frame, with the frame's pose.
///
/// Frames and signs: per body, everything about its dynamics-frame origin in its axes; the root's frame is the sole
/// frame; accelerations include the fictitious base acceleration −g; the result is the ground-on-robot wrench
/// (τ about the sole origin; f) and its columns, in the sole frame (rows τ_x, τ_y, τ_z, f_x, f_y, f_z).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/dynamics/body_frame_newton_euler.hpp"
#include "kickdyn/dynamics/frame_rotation.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/spatial/sin_cos.hpp"
#include "kickdyn/spatial/symmetric_matrix3.hpp"

namespace kickdyn {
namespace detail {

/// R_λ P: the parent's sole-frame axes permuted into the frame's at θ = 0.
template <AxisInParent kAxis, typename Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 3> permutedAxes(const DynamicsFrame<Scalar>& frame,
                                                             const Eigen::Matrix<Scalar, 3, 3>& parent_axes) {
  Eigen::Matrix<Scalar, 3, 3> axes;
  if constexpr (kAxis == AxisInParent::Z) {
    axes = parent_axes;
  } else if constexpr (kAxis == AxisInParent::X) {
    axes << parent_axes.col(1), parent_axes.col(2), parent_axes.col(0);
  } else if constexpr (kAxis == AxisInParent::Y) {
    axes << parent_axes.col(2), parent_axes.col(0), parent_axes.col(1);
  } else {
    for (int k = 0; k < 3; ++k) {
      axes.col(k) = times(parent_axes, Eigen::Matrix<Scalar, 3, 1>(frame.parent_R_frame.col(k)));
    }
  }
  return axes;
}

/// Outward step of body i: the frame's pose in the sole frame and its motion (ω, origin velocity v, ω̇, origin
/// acceleration a); the body's wrench f, n, momentum (L; p) and inertia rate dJ about its origin seed its subtree
/// sums: n = J ω̇ + ω × J ω + h × a, f = m a + ω̇ × h + ω × (ω × h), L = J ω + h × v, p = m v + ω × h (= dh/dt),
/// dJ = [ω×, J] + 2(h·v)·1 − v hᵀ − h vᵀ (h = m c, J about the origin).
// Luh, Walker & Paul 1980 (outward recursion); Carpentier & Mansard 2018, Sect. III (İ = v×* I − I v×)
template <AxisInParent kAxis, typename Scalar>
EIGEN_ALWAYS_INLINE void derivativeOutward(const DynamicsFrame<Scalar>& frame, const BodyFrameState<Scalar>& parent,
                                           BodyFrameState<Scalar>& state, const Scalar& theta_dot,
                                           const Scalar& theta_ddot) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const Scalar c = state.cos_theta;
  const Scalar s = state.sin_theta;
  const Vector3& parent_omega = parent.angular_velocity;
  const Vector3& parent_omega_dot = parent.angular_acceleration;
  Vector3 origin_velocity = parent.origin_velocity;
  Vector3 origin_acceleration = parent.origin_acceleration;
  Vector3 sole_p = parent.sole_p_frame;
  // The origin r is fixed in the parent: velocity v + ω×r, acceleration a + ω̇×r + ω×(ω×r).
  if (!frame.at_parent_origin) {
    const Vector3& r = frame.parent_p_frame;
    const Vector3 omega_r = parent_omega.cross(r);
    origin_velocity += omega_r;
    origin_acceleration += parent_omega_dot.cross(r) + parent_omega.cross(omega_r);
    sole_p += times(parent.sole_R_frame, r);
  }
  Vector3 omega = intoFrame<kAxis>(frame, c, s, parent_omega);
  omega(2) += theta_dot;
  Vector3 omega_dot = intoFrame<kAxis>(frame, c, s, parent_omega_dot);
  omega_dot(0) += omega(1) * theta_dot;
  omega_dot(1) -= omega(0) * theta_dot;
  omega_dot(2) += theta_ddot;
  const Vector3 v = intoFrame<kAxis>(frame, c, s, origin_velocity);
  const Vector3 a = intoFrame<kAxis>(frame, c, s, origin_acceleration);
  const Matrix3 axes = permutedAxes<kAxis>(frame, parent.sole_R_frame);

  const Scalar m = frame.mass;
  const Vector3& h = frame.first_moment;
  const SymmetricMatrix3<Scalar>& j = frame.rotational_inertia;
  const Vector3 omega_h = omega.cross(h);
  const Vector3 spin = j * omega;
  const Vector3 f = m * a + omega_dot.cross(h) + omega.cross(omega_h);
  const Vector3 n = j * omega_dot + omega.cross(spin) + h.cross(a);
  const Vector3 linear_momentum = m * v + omega_h;
  const Vector3 angular_momentum = spin + h.cross(v);
  // [ω×, J] entry by entry (its diagonal is 2(ω×J)_aa), then the terms in v.
  const Scalar t1 = omega(1) * j.xz;
  const Scalar t2 = omega(2) * j.xy;
  const Scalar t3 = omega(0) * j.yz;
  const Scalar hv = h.dot(v);
  const Scalar two(2);
  SymmetricMatrix3<Scalar> rate;
  rate.xx = two * (t1 - t2 + hv - v(0) * h(0));
  rate.yy = two * (t2 - t3 + hv - v(1) * h(1));
  rate.zz = two * (t3 - t1 + hv - v(2) * h(2));
  rate.xy = omega(2) * (j.xx - j.yy) + omega(1) * j.yz - omega(0) * j.xz - (v(0) * h(1) + h(0) * v(1));
  rate.xz = omega(1) * (j.zz - j.xx) - omega(2) * j.yz + omega(0) * j.xy - (v(0) * h(2) + h(0) * v(2));
  rate.yz = omega(0) * (j.yy - j.zz) + omega(2) * j.xz - omega(1) * j.xy - (v(1) * h(2) + h(1) * v(2));

  state.angular_velocity = omega;
  state.angular_acceleration = omega_dot;
  state.origin_velocity = v;
  state.origin_acceleration = a;
  state.sole_p_frame = sole_p;
  state.sole_R_frame.col(0) = c * axes.col(0) + s * axes.col(1);
  state.sole_R_frame.col(1) = c * axes.col(1) - s * axes.col(0);
  state.sole_R_frame.col(2) = axes.col(2);
  state.force = f;
  state.moment = n;
  state.subtree_linear_momentum = linear_momentum;
  state.subtree_angular_momentum = angular_momentum;
  state.subtree_rotational_inertia_rate = rate;
  state.subtree_rotational_inertia = j;
  state.subtree_first_moment = h;
}

/// Writes (sole_R n + sole_p × sole_R f; sole_R f), scaled by k, into a 6-row column: assigned or added.
template <typename Scalar, typename Column>
EIGEN_ALWAYS_INLINE void writeSoleColumn(const Eigen::Matrix<Scalar, 3, 3>& scaled_axes,
                                         const Eigen::Matrix<Scalar, 3, 1>& sole_p,
                                         const Eigen::Matrix<Scalar, 3, 1>& n, const Eigen::Matrix<Scalar, 3, 1>& f,
                                         bool assign, Column&& column) {
  const Eigen::Matrix<Scalar, 3, 1> sole_f = times(scaled_axes, f);
  const Eigen::Matrix<Scalar, 3, 1> sole_n = times(scaled_axes, n) + sole_p.cross(sole_f);
  if (assign) {
    column.template head<3>() = sole_n;
    column.template tail<3>() = sole_f;
  } else {
    column.template head<3>() += sole_n;
    column.template tail<3>() += sole_f;
  }
}

/// Inward step of body j, its subtree sums complete: the three columns in its frame (S = e_z, u = S × v_j),
///   ∂W/∂θ̈ = I^c S,   ∂W/∂θ̇ = İ^c S − 2 I^c u + S ×* h^c,
///   ∂W/∂θ = S ×* F − I^c (S × a_j − u × v_j) − u ×* h^c − İ^c u,
/// written out for S = e_z (with ḣ^c = p^c, the subtree's linear momentum), turned into the sole frame; then the sums
/// moved into the parent's frame and added to its own.
// kickdyn ZMP-derivative note, eqs. (D1)–(D3) and Sect. 4 (backward pass)
template <AxisInParent kAxis, typename Scalar, typename Jacobian>
EIGEN_ALWAYS_INLINE void derivativeInward(const DynamicsFrame<Scalar>& frame, const BodyFrameState<Scalar>& state,
                                          BodyFrameState<Scalar>& parent, Jacobian& dwrench_dq,
                                          Jacobian& dwrench_dqd, Jacobian& dwrench_dqdd) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const Vector3& w = state.angular_velocity;
  const Vector3& v = state.origin_velocity;
  const Vector3& w_dot = state.angular_acceleration;
  const Vector3& a = state.origin_acceleration;
  const Scalar m = frame.subtree_mass;
  const Vector3& h = state.subtree_first_moment;
  const SymmetricMatrix3<Scalar>& j = state.subtree_rotational_inertia;
  const SymmetricMatrix3<Scalar>& rate = state.subtree_rotational_inertia_rate;
  const Vector3& l = state.subtree_angular_momentum;
  const Vector3& p = state.subtree_linear_momentum;
  const Vector3& n = state.moment;
  const Vector3& f = state.force;
  const Scalar two(2);

  // (D1): I^c e_z = (J e_z; −h × e_z).
  const Vector3 dqdd_n(j.xz, j.yz, j.zz);
  const Vector3 dqdd_f(-h(1), h(0), Scalar(0));
  // (D2) with u = (u_ω; u_v) = (−ω_y, ω_x, 0; −v_y, v_x, 0): I^c u = (J u_ω + h × u_v; m u_v − h × u_ω).
  const Vector3 iu_n(-j.xx * w(1) + j.xy * w(0) - h(2) * v(0), -j.xy * w(1) + j.yy * w(0) - h(2) * v(1),
                     -j.xz * w(1) + j.yz * w(0) + h(0) * v(0) + h(1) * v(1));
  const Vector3 iu_f(h(2) * w(0) - m * v(1), h(2) * w(1) + m * v(0), -(h(0) * w(0) + h(1) * w(1)));
  const Vector3 dqd_n = Vector3(rate.xz - l(1), rate.yz + l(0), rate.zz) - two * iu_n;
  const Vector3 dqd_f = two * (Vector3(-p(1), p(0), Scalar(0)) - iu_f);
  // (D3): the base change b = S × a_j − u × v_j (spatial acceleration a_j = (ω̇; a − ω × v)), then
  // u ×* h^c + İ^c u = (u_ω × L + dJ u_ω; 2 u_ω × p).
  const Vector3 b_w(-w_dot(1) - w(0) * w(2), w_dot(0) - w(1) * w(2), w(0) * w(0) + w(1) * w(1));
  const Vector3 b_v(-a(1) - two * w(0) * v(2), a(0) - two * w(1) * v(2), two * (w(0) * v(0) + w(1) * v(1)));
  const Vector3 ib_n = j * b_w + h.cross(b_v);
  const Vector3 ib_f = m * b_v - h.cross(b_w);
  const Vector3 bias_n(w(0) * l(2) - rate.xx * w(1) + rate.xy * w(0), w(1) * l(2) - rate.xy * w(1) + rate.yy * w(0),
                       -(w(1) * l(1) + w(0) * l(0)) - rate.xz * w(1) + rate.yz * w(0));
  const Vector3 bias_f(two * w(0) * p(2), two * w(1) * p(2), -two * (w(1) * p(1) + w(0) * p(0)));
  const Vector3 dq_n = Vector3(-n(1), n(0), Scalar(0)) - ib_n - bias_n;
  const Vector3 dq_f = Vector3(-f(1), f(0), Scalar(0)) - ib_f - bias_f;

  const Matrix3 scaled_axes = frame.multiplier * state.sole_R_frame;
  const Vector3& sole_p = state.sole_p_frame;
  writeSoleColumn(scaled_axes, sole_p, dqdd_n, dqdd_f, frame.assigns_columns, dwrench_dqdd.col(frame.coordinate));
  writeSoleColumn(scaled_axes, sole_p, dqd_n, dqd_f, frame.assigns_columns, dwrench_dqd.col(frame.coordinate));
  writeSoleColumn(scaled_axes, sole_p, dq_n, dq_f, frame.assigns_columns, dwrench_dq.col(frame.coordinate));

  // Into the parent's frame: forces and momenta turn and gain r × (·); J moves to the parent's origin with
  // k = h + m r/2, dJ with k = ḣ = p.
  const Scalar c = state.cos_theta;
  const Scalar s = state.sin_theta;
  const Vector3 parent_f = intoParent<kAxis>(frame, c, s, f);
  Vector3 parent_n = intoParent<kAxis>(frame, c, s, n);
  const bool root_parent = frame.parent == 0;
  if (!frame.at_parent_origin) {
    parent_n += frame.parent_p_frame.cross(parent_f);
  }
  parent.force += parent_f;
  parent.moment += parent_n;
  if (root_parent) {
    return;  // the root keeps only the wrench
  }
  const FrameTurn<Scalar> turn{c, s, c * c - s * s, two * c * s};
  const Vector3 parent_p = intoParent<kAxis>(frame, c, s, p);
  Vector3 parent_l = intoParent<kAxis>(frame, c, s, l);
  Vector3 parent_h = intoParent<kAxis>(frame, c, s, h);
  SymmetricMatrix3<Scalar> parent_j = intoParent<kAxis>(frame, turn, j);
  SymmetricMatrix3<Scalar> parent_rate = intoParent<kAxis>(frame, turn, rate);
  if (!frame.at_parent_origin) {
    const Vector3 r = frame.parent_p_frame;
    const Vector3 half_mass_r = (Scalar(0.5) * m) * r;
    const Vector3 k = parent_h + half_mass_r;
    parent_j = parent_j.shifted(k, r);
    parent_rate = parent_rate.shifted(parent_p, r);
    parent_h = k + half_mass_r;
    parent_l += r.cross(parent_p);
  }
  parent.subtree_linear_momentum += parent_p;
  parent.subtree_angular_momentum += parent_l;
  parent.subtree_first_moment += parent_h;
  parent.subtree_rotational_inertia += parent_j;
  parent.subtree_rotational_inertia_rate += parent_rate;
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
  auto& states = workspace.body_frame;
  BodyFrameState<Scalar>& root = states[0];
  root.angular_velocity.setZero();
  root.angular_acceleration.setZero();
  root.origin_velocity.setZero();
  root.origin_acceleration = -gravity;
  root.sole_R_frame.setIdentity();
  root.sole_p_frame.setZero();
  const SpatialInertia<Scalar>& root_inertia = model.rootInertia();
  root.force = -root_inertia.mass * gravity;
  root.moment = -root_inertia.first_moment.cross(gravity);

  const Eigen::Index count = model.numBodies();
  for (Eigen::Index i = 1; i < count; ++i) {
    const DynamicsFrame<Scalar>& frame = model.dynamicsFrame(i);
    BodyFrameState<Scalar>& state = states[static_cast<std::size_t>(i)];
    const Scalar theta = frame.multiplier * q(frame.coordinate) + frame.offset;
    const Scalar theta_dot = frame.multiplier * qd(frame.coordinate);
    const Scalar theta_ddot = frame.multiplier * qdd(frame.coordinate);
    sinCos(theta, state.sin_theta, state.cos_theta);
    const BodyFrameState<Scalar>& parent = states[static_cast<std::size_t>(frame.parent)];
    withAxis(frame.axis_in_parent, [&](auto axis) {
      derivativeOutward<decltype(axis)::value>(frame, parent, state, theta_dot, theta_ddot);
    });
  }
  for (Eigen::Index i = count - 1; i >= 1; --i) {
    const DynamicsFrame<Scalar>& frame = model.dynamicsFrame(i);
    const BodyFrameState<Scalar>& state = states[static_cast<std::size_t>(i)];
    BodyFrameState<Scalar>& parent = states[static_cast<std::size_t>(frame.parent)];
    withAxis(frame.axis_in_parent, [&](auto axis) {
      derivativeInward<decltype(axis)::value>(frame, state, parent, dwrench_dq, dwrench_dqd, dwrench_dqdd);
    });
  }
  moment = root.moment;
  force = root.force;
}

}  // namespace detail
}  // namespace kickdyn
