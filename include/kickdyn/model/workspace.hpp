/// @file workspace.hpp
/// Every per-cycle buffer of the kinematics and dynamics of one Model, sized once in the constructor.
///
/// `bodies` is in the root frame (the support sole frame, the world of the dynamics) about its origin O, in
/// Featherstone's [angular; linear] order: after computeForwardKinematics, body i has the pose sole_R_body,
/// sole_p_body, the spatial velocity (ω; v_O) and the spatial acceleration (ω̇; v̇_O). `body_frame` holds the
/// quantities of the ground-wrench and derivative passes, each in a frame of its body; computeGroundWrench,
/// computeZmp and computeZmpDerivatives touch only that.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/spatial/inertia.hpp"
#include "kickdyn/spatial/symmetric_matrix3.hpp"

#include <vector>

namespace kickdyn {

template <typename Scalar>
struct BodyState {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Matrix3 sole_R_body = Matrix3::Identity();
  Vector3 sole_p_body = Vector3::Zero();              ///< [m]
  MotionVector<Scalar> joint_axis = MotionVector<Scalar>::Zero();  ///< S = (ω̂; p×ω̂) of the body's joint
  MotionVector<Scalar> velocity = MotionVector<Scalar>::Zero();    ///< (ω; v_O) [rad/s; m/s]
  MotionVector<Scalar> acceleration = MotionVector<Scalar>::Zero();  ///< (ω̇; v̇_O) [rad/s²; m/s²]
};

/// The three derivative columns of one joint in its dynamics frame, each a wrench (n about the frame origin; f).
template <typename Scalar>
struct FrameColumns {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  Vector3 dq_n = Vector3::Zero();    ///< ∂W/∂θ [N m/rad]
  Vector3 dq_f = Vector3::Zero();    ///< [N/rad]
  Vector3 dqd_n = Vector3::Zero();   ///< ∂W/∂θ̇
  Vector3 dqd_f = Vector3::Zero();
  Vector3 dqdd_n = Vector3::Zero();  ///< ∂W/∂θ̈
  Vector3 dqdd_f = Vector3::Zero();
};

/// Per body, for the ground-wrench pass (dynamics/body_frame_newton_euler.hpp: in the body frame) and the derivative
/// pass (dynamics/wrench_derivative_pass.hpp: in the dynamics frame, model/dynamics_frame.hpp); the sole frame for
/// the root. Vectors about the frame origin; accelerations include the fictitious base acceleration −g.
template <typename Scalar>
struct BodyFrameState {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  Vector3 angular_velocity = Vector3::Zero();      ///< ω [rad/s]
  Vector3 angular_acceleration = Vector3::Zero();  ///< ω̇ [rad/s²]
  Vector3 origin_acceleration = Vector3::Zero();   ///< of the frame origin, with −g [m/s²]
  Vector3 force = Vector3::Zero();                 ///< wrench of the body's subtree, incl. weight [N]
  Vector3 moment = Vector3::Zero();                ///< about the frame origin [N m]
  Scalar cos_theta = Scalar(1);
  Scalar sin_theta = Scalar(0);
  // Derivative pass only.
  Vector3 origin_velocity = Vector3::Zero();       ///< [m/s]
  Matrix3 sole_R_frame = Matrix3::Identity();      ///< the frame's axes in the sole frame
  Vector3 sole_p_frame = Vector3::Zero();          ///< the frame origin in the sole frame [m]
  Vector3 subtree_first_moment = Vector3::Zero();  ///< Σ m_i c_i [kg m]
  SymmetricMatrix3<Scalar> subtree_rotational_inertia;  ///< Σ J_i [kg m²]
  SymmetricMatrix3<Scalar> subtree_rotational_inertia_rate;  ///< Σ dJ_i/dt [kg m²/s]
  Vector3 subtree_angular_momentum = Vector3::Zero();  ///< [kg m²/s]
  Vector3 subtree_linear_momentum = Vector3::Zero();   ///< also the rate of the subtree's first moment [kg m/s]
  FrameColumns<Scalar> frame_columns;  ///< the joint's columns, kept by the ZMP-only derivative pass
};

template <typename Scalar>
class Workspace {
 public:
  explicit Workspace(const Model<Scalar>& model)
      : bodies(static_cast<std::size_t>(model.numBodies())),
        body_frame(static_cast<std::size_t>(model.numBodies())) {}

  /// Per body, index 0 = root (identity pose, zero velocity).
  std::vector<BodyState<Scalar>, Eigen::aligned_allocator<BodyState<Scalar>>> bodies;
  /// Per body, body-frame quantities of the wrench pass.
  std::vector<BodyFrameState<Scalar>, Eigen::aligned_allocator<BodyFrameState<Scalar>>> body_frame;
};

}  // namespace kickdyn
