/// @file body_frame_newton_euler.hpp
/// The ground wrench by Newton–Euler in each body's own frame: angular velocity, angular acceleration and the
/// acceleration of the joint origin go out from the support foot, each body's wrench comes back, summed, to the sole.
///
/// Why body frames: a body frame has its z axis on the joint axis, so the joint turns every vector by Rz(θ) after a
/// constant rotation P that is, for axis-aligned joints, a signed permutation, and the inertias are constants. The
/// pass needs no rotation matrix, no root-frame inertia and no spatial cross products (docs/benchmarks.md). The
/// derivative pass (wrench_derivative_pass.hpp) computes the same wrench by a second route, in dynamics frames.
///
/// Frames and signs: body i's quantities are in body i's frame (origin on its joint axis, z along it); the root body's
/// frame is the sole frame. The base acceleration is −g (gravity in the sole frame), so that every body's wrench
/// includes its weight and the sum at the root is the ground-on-robot wrench (τ about the sole origin; f) of
/// ground_wrench.hpp.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/dynamics/frame_rotation.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/spatial/sin_cos.hpp"

namespace kickdyn {
namespace detail {

/// Rz(θ)ᵀ Pᵀ x: a parent-frame vector in the child's body frame (P = parent_R_joint).
template <typename Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 1> parentToBody(const JointBody<Scalar>& body, const Scalar& c,
                                                             const Scalar& s, const Eigen::Matrix<Scalar, 3, 1>& x) {
  Eigen::Matrix<Scalar, 3, 1> joint;
  if (body.is_signed_permutation) {
    joint(0) = body.permutation_sign[0] * x(body.permutation[0]);
    joint(1) = body.permutation_sign[1] * x(body.permutation[1]);
    joint(2) = body.permutation_sign[2] * x(body.permutation[2]);
  } else {
    joint = timesTransposed(body.parent_R_joint, x);
  }
  return Eigen::Matrix<Scalar, 3, 1>(c * joint(0) + s * joint(1), c * joint(1) - s * joint(0), joint(2));
}

/// P Rz(θ) y: a body-frame vector in the parent's frame.
template <typename Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 1> bodyToParent(const JointBody<Scalar>& body, const Scalar& c,
                                                             const Scalar& s, const Eigen::Matrix<Scalar, 3, 1>& y) {
  const Eigen::Matrix<Scalar, 3, 1> joint(c * y(0) - s * y(1), s * y(0) + c * y(1), y(2));
  Eigen::Matrix<Scalar, 3, 1> x;
  if (body.is_signed_permutation) {
    x(body.permutation[0]) = body.permutation_sign[0] * joint(0);
    x(body.permutation[1]) = body.permutation_sign[1] * joint(1);
    x(body.permutation[2]) = body.permutation_sign[2] * joint(2);
  } else {
    x = times(body.parent_R_joint, joint);
  }
  return x;
}

/// The ground-on-robot wrench (τ about the sole origin; f) for (q, q̇, q̈) and gravity g, in the sole frame.
/// Fills workspace.body_frame; leaves the root-frame buffers (poses, spatial motions) untouched.
// Luh, Walker & Paul 1980 (body-frame recursive Newton–Euler), outward and inward recursions, with the base
// accelerated by −g; Wenk & Röfer 2014, Sect. 3.1 (only the wrench at the support foot is needed)
template <typename Scalar>
KICKDYN_FLATTEN void bodyFrameGroundWrench(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                           const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& qd,
                                           const ConstVectorRef<Scalar>& qdd,
                                           const Eigen::Matrix<Scalar, 3, 1>& gravity,
                                           Eigen::Matrix<Scalar, 3, 1>& moment,
                                           Eigen::Matrix<Scalar, 3, 1>& force) noexcept {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  auto& states = workspace.body_frame;
  BodyFrameState<Scalar>& root = states[0];
  root.angular_velocity.setZero();
  root.angular_acceleration.setZero();
  root.origin_acceleration = -gravity;
  // The root body's own wrench: its weight, about the sole origin.
  const SpatialInertia<Scalar>& root_inertia = model.rootInertia();
  root.force = -root_inertia.mass * gravity;
  root.moment = -root_inertia.first_moment.cross(gravity);

  const Eigen::Index count = model.numBodies();
  for (Eigen::Index i = 1; i < count; ++i) {
    const JointBody<Scalar>& body = model.body(i);
    const BodyFrameState<Scalar>& parent = states[static_cast<std::size_t>(body.parent)];
    BodyFrameState<Scalar>& state = states[static_cast<std::size_t>(i)];
    const Scalar theta = body.multiplier * q(body.coordinate) + body.offset;
    const Scalar theta_dot = body.multiplier * qd(body.coordinate);
    const Scalar theta_ddot = body.multiplier * qdd(body.coordinate);
    Scalar s;
    Scalar c;
    sinCos(theta, s, c);
    state.cos_theta = c;
    state.sin_theta = s;

    // The joint origin r is fixed in the parent: its acceleration a + ω̇×r + ω×(ω×r), in the parent's frame.
    Vector3 joint_acceleration = parent.origin_acceleration;
    if (!body.at_parent_origin) {
      const Vector3& r = body.parent_p_joint;
      const Vector3 parent_omega_r = parent.angular_velocity.cross(r);
      joint_acceleration += parent.angular_acceleration.cross(r) + parent.angular_velocity.cross(parent_omega_r);
    }
    Vector3 omega = parentToBody(body, c, s, parent.angular_velocity);
    omega(2) += theta_dot;
    // ω̇ = Rᵀω̇_λ + e_z θ̈ + ω × e_z θ̇, with ω × e_z = (ω_y, −ω_x, 0).
    Vector3 omega_dot = parentToBody(body, c, s, parent.angular_acceleration);
    omega_dot(0) += omega(1) * theta_dot;
    omega_dot(1) -= omega(0) * theta_dot;
    omega_dot(2) += theta_ddot;
    state.angular_velocity = omega;
    state.angular_acceleration = omega_dot;
    state.origin_acceleration = parentToBody(body, c, s, joint_acceleration);

    // Newton–Euler about the COM c: f = m c̈, n_origin = c × f + Ī ω̇ + ω × Ī ω.
    const Vector3& com = body.com;
    const Vector3 omega_com = omega.cross(com);
    const Vector3 com_acceleration = state.origin_acceleration + omega_dot.cross(com) + omega.cross(omega_com);
    const Vector3 f = body.mass * com_acceleration;
    const Vector3 spin = body.inertia_about_com.lazyProduct(omega);
    state.force = f;
    state.moment = body.inertia_about_com.lazyProduct(omega_dot) + omega.cross(spin) + com.cross(f);
  }

  for (Eigen::Index i = count - 1; i >= 1; --i) {
    const JointBody<Scalar>& body = model.body(i);
    const BodyFrameState<Scalar>& state = states[static_cast<std::size_t>(i)];
    BodyFrameState<Scalar>& parent = states[static_cast<std::size_t>(body.parent)];
    const Vector3 f = bodyToParent(body, state.cos_theta, state.sin_theta, state.force);
    parent.force += f;
    parent.moment += bodyToParent(body, state.cos_theta, state.sin_theta, state.moment);
    if (!body.at_parent_origin) {
      parent.moment += body.parent_p_joint.cross(f);
    }
  }
  moment = root.moment;
  force = root.force;
}

}  // namespace detail
}  // namespace kickdyn
