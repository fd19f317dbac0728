/// @file forward.hpp
/// Forward kinematics of a Model: pose, spatial velocity and spatial acceleration of every body, in the root (sole)
/// frame about its origin O; and the pose of any link.
///
/// The root is fixed: zero velocity and acceleration. Spatial acceleration (ω̇; v̇_O) is Featherstone's: the classical
/// acceleration of a body point at p is v̇_O + ω̇×p + ω×(v_O + ω×p). Inputs q, q̇, q̈ are coordinates
/// (Model::numCoordinates(), rad, rad/s, rad/s²).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/spatial/force.hpp"
#include "kickdyn/spatial/motion.hpp"
#include "kickdyn/spatial/sin_cos.hpp"
#include "kickdyn/spatial/transform.hpp"
#include "kickdyn/status.hpp"

#include <vector>

/// Inline every call inside a hot pass (GCC, Clang): at -O2 their inliner otherwise leaves Eigen's small fixed-size
/// kernels as calls, which costs more than the arithmetic.
#if defined(__GNUC__) || defined(__clang__)
#define KICKDYN_FLATTEN __attribute__((flatten))
#else
#define KICKDYN_FLATTEN
#endif

namespace kickdyn {

namespace detail {

/// How much of the forward pass to run: poses only; or poses, velocities and accelerations.
enum class PassLevel { Poses, Motion };

template <typename Scalar>
using ConstVectorRef = Eigen::Ref<const typename Model<Scalar>::VectorX>;

template <typename Scalar>
Status checkCoordinates(const Model<Scalar>& model, const ConstVectorRef<Scalar>& values) noexcept {
  if (values.size() != model.numCoordinates()) {
    return Status::DimensionMismatch;
  }
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!isFinite(values(i))) {
      return Status::InvalidInput;
    }
  }
  return Status::Ok;
}

template <typename Scalar>
Status checkMotion(const Model<Scalar>& model, const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& qd,
                   const ConstVectorRef<Scalar>& qdd) noexcept {
  if (q.size() != model.numCoordinates() || qd.size() != model.numCoordinates() ||
      qdd.size() != model.numCoordinates()) {
    return Status::DimensionMismatch;
  }
  // x·0 is 0 for every finite x and NaN for NaN and ±Inf: three vectorisable sums instead of 3n comparisons.
  const Scalar probe = (q.array() * Scalar(0)).sum() + (qd.array() * Scalar(0)).sum() + (qdd.array() * Scalar(0)).sum();
  return probe == Scalar(0) ? Status::Ok : Status::InvalidInput;
}

/// The pose of body i from its parent's (already computed) pose; returns the joint frame's axes sole_R_joint.
template <typename Scalar>
inline Eigen::Matrix<Scalar, 3, 3> bodyPose(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                            const ConstVectorRef<Scalar>& q, Eigen::Index i) noexcept {
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const JointBody<Scalar>& body = model.body(i);
  const BodyState<Scalar>& parent = workspace.bodies[static_cast<std::size_t>(body.parent)];
  BodyState<Scalar>& state = workspace.bodies[static_cast<std::size_t>(i)];

  const Scalar theta = body.multiplier * q(body.coordinate) + body.offset;
  Matrix3 sole_R_joint;
  if (body.is_signed_permutation) {
    sole_R_joint.col(0) = body.permutation_sign[0] * parent.sole_R_body.col(body.permutation[0]);
    sole_R_joint.col(1) = body.permutation_sign[1] * parent.sole_R_body.col(body.permutation[1]);
    sole_R_joint.col(2) = body.permutation_sign[2] * parent.sole_R_body.col(body.permutation[2]);
  } else {
    sole_R_joint = parent.sole_R_body.lazyProduct(body.parent_R_joint);
  }
  Scalar s;
  Scalar c;
  sinCos(theta, s, c);
  state.sole_R_body.col(0) = c * sole_R_joint.col(0) + s * sole_R_joint.col(1);
  state.sole_R_body.col(1) = c * sole_R_joint.col(1) - s * sole_R_joint.col(0);
  state.sole_R_body.col(2) = sole_R_joint.col(2);
  state.sole_p_body = parent.sole_p_body;
  if (!body.at_parent_origin) {
    state.sole_p_body += parent.sole_R_body * body.parent_p_joint;
  }
  return sole_R_joint;
}

/// One pass from the root to the leaves. v_0 = 0, a_0 = base_acceleration (0 for kinematics);
/// v_i = v_λ + S_i θ̇_i, a_i = a_λ + S_i θ̈_i + (v_i × S_i) θ̇_i.
// Featherstone 2008, Table 5.1 (RNEA forward pass), in root coordinates
template <PassLevel kLevel, typename Scalar>
KICKDYN_FLATTEN void forwardPass(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& qd,
                                const ConstVectorRef<Scalar>& qdd,
                                const MotionVector<Scalar>& base_acceleration) noexcept {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  constexpr bool kMotion = kLevel != PassLevel::Poses;

  auto& root = workspace.bodies[0];
  root.sole_R_body.setIdentity();
  root.sole_p_body.setZero();
  root.joint_axis.setZero();
  root.velocity.setZero();
  root.acceleration = base_acceleration;

  const Eigen::Index count = model.numBodies();
  for (Eigen::Index i = 1; i < count; ++i) {
    const Eigen::Matrix<Scalar, 3, 3> sole_R_joint = bodyPose(model, workspace, q, i);
    if constexpr (kMotion) {
      const JointBody<Scalar>& body = model.body(i);
      const BodyState<Scalar>& parent = workspace.bodies[static_cast<std::size_t>(body.parent)];
      BodyState<Scalar>& state = workspace.bodies[static_cast<std::size_t>(i)];
      const Scalar theta_dot = body.multiplier * qd(body.coordinate);
      const Scalar theta_ddot = body.multiplier * qdd(body.coordinate);
      const Vector3 axis = sole_R_joint.col(2);
      state.joint_axis.template head<3>() = axis;
      state.joint_axis.template tail<3>() = state.sole_p_body.cross(axis);
      state.velocity = parent.velocity + state.joint_axis * theta_dot;
      state.acceleration =
          parent.acceleration + state.joint_axis * theta_ddot + crossMotion(state.velocity, state.joint_axis) * theta_dot;
    }
  }
}

}  // namespace detail

/// Poses of every body for the angles q (velocities and accelerations are left as they were).
template <typename Scalar>
Status computeForwardKinematics(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                const detail::ConstVectorRef<Scalar>& q) noexcept {
  const Status status = detail::checkCoordinates(model, q);
  if (status != Status::Ok) {
    return status;
  }
  detail::forwardPass<detail::PassLevel::Poses, Scalar>(model, workspace, q, q, q, MotionVector<Scalar>::Zero());
  return Status::Ok;
}

/// Poses of the listed bodies only, for the angles q: `bodies` in ascending order, each body's parent the root,
/// listed before it or posed for the same q before the call (e.g. the chain from the root to one body,
/// chainToRoot(), then the other bodies). The other bodies keep their poses; a link pose is valid only for a posed
/// body. For the parts of a cycle that need one chain, not the whole tree.
template <typename Scalar>
KICKDYN_FLATTEN Status computeChainPoses(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                         const detail::ConstVectorRef<Scalar>& q,
                                         const std::vector<Eigen::Index>& bodies) noexcept {
  const Status status = detail::checkCoordinates(model, q);
  if (status != Status::Ok) {
    return status;
  }
  workspace.bodies[0].sole_R_body.setIdentity();
  workspace.bodies[0].sole_p_body.setZero();
  for (const Eigen::Index i : bodies) {
    static_cast<void>(detail::bodyPose(model, workspace, q, i));
  }
  return Status::Ok;
}

/// The bodies from the root (excluded) to `body` (included), in ascending order: the list computeChainPoses() takes.
template <typename Scalar>
std::vector<Eigen::Index> chainToRoot(const Model<Scalar>& model, Eigen::Index body) {
  std::vector<Eigen::Index> chain;
  for (; body > 0; body = model.body(body).parent) {
    chain.insert(chain.begin(), body);
  }
  return chain;
}

/// Poses, spatial velocities and spatial accelerations of every body for (q, q̇, q̈).
// Featherstone 2008, eqs. (5.7), (5.8)
template <typename Scalar>
Status computeForwardKinematics(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                const detail::ConstVectorRef<Scalar>& q, const detail::ConstVectorRef<Scalar>& qd,
                                const detail::ConstVectorRef<Scalar>& qdd) noexcept {
  const Status status = detail::checkMotion(model, q, qd, qdd);
  if (status != Status::Ok) {
    return status;
  }
  detail::forwardPass<detail::PassLevel::Motion, Scalar>(model, workspace, q, qd, qdd, MotionVector<Scalar>::Zero());
  return Status::Ok;
}

/// sole_X_link of link `link_index` (Model::linkIndex) from the poses of the last forward kinematics.
template <typename Scalar>
PluckerTransform<Scalar> linkPose(const Model<Scalar>& model, const Workspace<Scalar>& workspace,
                                  Eigen::Index link_index) noexcept {
  const LinkFrame<Scalar>& link = model.links()[static_cast<std::size_t>(link_index)];
  const BodyState<Scalar>& body = workspace.bodies[static_cast<std::size_t>(link.body)];
  PluckerTransform<Scalar> sole_X_link;
  sole_X_link.rotation.noalias() = body.sole_R_body * link.body_X_link.rotation;
  sole_X_link.translation = body.sole_p_body + body.sole_R_body * link.body_X_link.translation;
  return sole_X_link;
}

}  // namespace kickdyn
