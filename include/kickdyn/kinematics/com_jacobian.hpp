/// @file com_jacobian.hpp
/// The centre-of-mass Jacobian ∂c/∂q of a Model (3 × numCoordinates), in the root (sole) frame [m/rad].
///
/// Subtree-mass form: a revolute joint i with world axis â_i through p_i turns its whole subtree (mass m_i, first
/// moment h_i = Σ m_k c_k) rigidly, so ∂(M c)/∂θ_i = â_i × (h_i − m_i p_i). Coordinates collect their joints by the
/// mimic chain rule (column of q_j += multiplier · joint column), so a coupled NAO HipYawPitch gets both hips.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/status.hpp"

namespace kickdyn {

/// The result and the per-body buffers of the COM Jacobian, sized once for a model.
template <typename Scalar>
class CenterOfMassJacobian {
 public:
  explicit CenterOfMassJacobian(const Model<Scalar>& model)
      : dcom_dq(3, model.numCoordinates()),
        subtree_mass(model.numBodies()),
        subtree_first_moment(3, model.numBodies()) {
    dcom_dq.setZero();
    subtree_mass.setZero();
    subtree_first_moment.setZero();
  }

  /// ∂c/∂q [m/rad], column j = coordinate j (Model coordinate order).
  Eigen::Matrix<Scalar, 3, Eigen::Dynamic> dcom_dq;
  /// Per body (index 0 = root): mass [kg] and first moment Σ m c [kg m] of the body and its descendants.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> subtree_mass;
  Eigen::Matrix<Scalar, 3, Eigen::Dynamic> subtree_first_moment;
};

/// ∂c/∂q from the poses of the last forward kinematics (zero for a massless robot).
// kickdyn kinematics note, eq. (K5)
template <typename Scalar>
void centerOfMassJacobian(const Model<Scalar>& model, const Workspace<Scalar>& workspace,
                          CenterOfMassJacobian<Scalar>& jacobian) noexcept {
  const Eigen::Index count = model.numBodies();
  jacobian.subtree_mass(0) = model.rootInertia().mass;
  jacobian.subtree_first_moment.col(0) = model.rootInertia().first_moment;
  for (Eigen::Index i = 1; i < count; ++i) {
    const JointBody<Scalar>& body = model.body(i);
    const BodyState<Scalar>& state = workspace.bodies[static_cast<std::size_t>(i)];
    jacobian.subtree_mass(i) = body.mass;
    jacobian.subtree_first_moment.col(i) = body.mass * (state.sole_p_body + state.sole_R_body * body.com);
  }
  // Bodies are in topological order (parent < child): one backward sweep accumulates every subtree.
  for (Eigen::Index i = count - 1; i >= 1; --i) {
    const Eigen::Index parent = model.body(i).parent;
    jacobian.subtree_mass(parent) += jacobian.subtree_mass(i);
    jacobian.subtree_first_moment.col(parent) += jacobian.subtree_first_moment.col(i);
  }
  jacobian.dcom_dq.setZero();
  const Scalar total_mass = model.totalMass();
  if (!(total_mass > Scalar(0))) {
    return;
  }
  for (Eigen::Index i = 1; i < count; ++i) {
    const JointBody<Scalar>& body = model.body(i);
    const BodyState<Scalar>& state = workspace.bodies[static_cast<std::size_t>(i)];
    const Eigen::Matrix<Scalar, 3, 1> axis = state.sole_R_body.col(2);
    const Eigen::Matrix<Scalar, 3, 1> moment =
        jacobian.subtree_first_moment.col(i) - jacobian.subtree_mass(i) * state.sole_p_body;
    jacobian.dcom_dq.col(body.coordinate) += (body.multiplier / total_mass) * axis.cross(moment);
  }
}

/// Runs the pose pass for q, then centerOfMassJacobian().
template <typename Scalar>
Status computeCenterOfMassJacobian(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                   const detail::ConstVectorRef<Scalar>& q,
                                   CenterOfMassJacobian<Scalar>& jacobian) noexcept {
  const Status status = computeForwardKinematics(model, workspace, q);
  if (status == Status::Ok) {
    centerOfMassJacobian(model, workspace, jacobian);
  }
  return status;
}

}  // namespace kickdyn
