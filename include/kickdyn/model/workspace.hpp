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

/// The lane-pair storage of BodyFrameState: 2×N, not aligned (the passes load its pairs unaligned).
template <typename Scalar, int kColumns>
using LanePairStorage = Eigen::Matrix<Scalar, 2, kColumns, Eigen::ColMajor | Eigen::DontAlign>;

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
  Vector3 force = Vector3::Zero();                 ///< wrench of the body's subtree, incl. weight [N] (wrench pass)
  Vector3 moment = Vector3::Zero();                ///< about the frame origin [N m] (wrench pass)
  Scalar cos_theta = Scalar(1);
  Scalar sin_theta = Scalar(0);
  // Derivative passes only (dynamics/wrench_derivative_pass.hpp), in the dynamics frame; lane pairs (rows 0, 1 of a
  // 2×3 matrix, column k = component k) as dynamics/lane_pair.hpp moves them.
  LanePairStorage<Scalar, 3> angular_motion = LanePairStorage<Scalar, 3>::Zero();  ///< ω [rad/s]; ω̇ [rad/s²]
  /// the origin's velocity v [m/s]; acceleration a, with −g [m/s²]
  LanePairStorage<Scalar, 3> linear_motion = LanePairStorage<Scalar, 3>::Zero();
  Matrix3 sole_R_frame = Matrix3::Identity();      ///< the frame's axes in the sole frame
  Vector3 sole_p_frame = Vector3::Zero();          ///< the frame origin in the sole frame [m]
  Vector3 subtree_first_moment = Vector3::Zero();  ///< Σ m_i c_i [kg m]
  /// The subtree sums that move into the parent's frame together, as lane pairs: the subtree's linear momentum p
  /// [kg m/s] (also the rate of its first moment) and wrench force f [N]; its angular momentum L [kg m²/s] and moment
  /// n [N m]; its rotational inertia Σ J_i [kg m²] and that inertia's rate [kg m²/s] (columns xx, yy, zz, xy, xz, yz).
  LanePairStorage<Scalar, 3> subtree_linear_momentum_and_force = LanePairStorage<Scalar, 3>::Zero();
  LanePairStorage<Scalar, 3> subtree_angular_momentum_and_moment = LanePairStorage<Scalar, 3>::Zero();
  LanePairStorage<Scalar, 6> subtree_rotational_inertia_and_rate = LanePairStorage<Scalar, 6>::Zero();
  /// The joint's ∂W/∂θ (row 0) and ∂W/∂θ̇ (row 1) columns (n_x, n_y, n_z, f_x, f_y, f_z), kept as lane pairs by
  /// the ZMP-only derivative pass.
  LanePairStorage<Scalar, 6> angle_and_rate_columns = LanePairStorage<Scalar, 6>::Zero();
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
