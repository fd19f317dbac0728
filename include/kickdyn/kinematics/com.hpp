/// @file com.hpp
/// Centre of mass and total mass of a Model, in the root (sole) frame [m], [kg].
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/status.hpp"

namespace kickdyn {

/// c = Σ m_i c_i / Σ m_i from the poses of the last forward kinematics (the origin for a massless robot).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> centerOfMass(const Model<Scalar>& model, const Workspace<Scalar>& workspace) noexcept {
  Eigen::Matrix<Scalar, 3, 1> first_moment = model.rootInertia().first_moment;
  for (Eigen::Index i = 1; i < model.numBodies(); ++i) {
    const JointBody<Scalar>& body = model.body(i);
    const BodyState<Scalar>& state = workspace.bodies[static_cast<std::size_t>(i)];
    first_moment += body.mass * (state.sole_p_body + state.sole_R_body * body.com);
  }
  if (!(model.totalMass() > Scalar(0))) {
    return Eigen::Matrix<Scalar, 3, 1>::Zero();
  }
  return first_moment / model.totalMass();
}

/// Runs the pose pass for q, then centerOfMass().
template <typename Scalar>
Status computeCenterOfMass(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                           const detail::ConstVectorRef<Scalar>& q, Eigen::Matrix<Scalar, 3, 1>& com) noexcept {
  const Status status = computeForwardKinematics(model, workspace, q);
  if (status == Status::Ok) {
    com = centerOfMass(model, workspace);
  }
  return status;
}

/// Total mass [kg] (the root body's included).
template <typename Scalar>
Scalar totalMass(const Model<Scalar>& model) noexcept {
  return model.totalMass();
}

}  // namespace kickdyn
