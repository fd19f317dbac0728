/// @file support_leg_zmp_derivatives.hpp
/// The per-cycle input of the ZMP-LQR balancer: ZMP derivatives with respect to the four balancing joints of the
/// support leg, and the adapter that picks them out of the full 2×n derivative matrices.
///
/// Conventions (docs/conventions.md): ZMP in the support-foot sole frame [m], row 0 = x, row 1 = y; joint angles as
/// in the robot description [rad]. Columns of each 2×3 block: ∂p/∂θ [m/rad], ∂p/∂θ̇ [m·s/rad], ∂p/∂θ̈ [m·s²/rad]
/// (Wenk & Röfer 2014, eq. (10)).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

namespace kickdyn {

template <typename Scalar>
struct SupportLegZmpDerivatives {
  /// Column 0: ∂p/∂θ, column 1: ∂p/∂θ̇, column 2: ∂p/∂θ̈ of one joint.
  using JointColumns = Eigen::Matrix<Scalar, 2, 3>;
  JointColumns hip_pitch = JointColumns::Zero();
  JointColumns ankle_pitch = JointColumns::Zero();
  JointColumns hip_roll = JointColumns::Zero();
  JointColumns ankle_roll = JointColumns::Zero();
};

/// Where the four joints sit among the columns of dzmp_dq, dzmp_dqd, dzmp_dqdd (the model's coordinate order).
struct SupportLegJointColumns {
  Eigen::Index hip_pitch = 0;
  Eigen::Index ankle_pitch = 0;
  Eigen::Index hip_roll = 0;
  Eigen::Index ankle_roll = 0;
};

/// Copies the four joints' columns out of the 2×n matrices. Statuses: DimensionMismatch (a matrix is not 2×n with
/// the same n, or a column index lies outside [0, n)), InvalidInput (NaN/Inf in a used column). Allocation-free for
/// any column-major matrix with 2 rows (e.g. Matrix<Scalar, 2, Dynamic> or MatrixX).
template <typename Scalar>
Status extractSupportLegZmpDerivatives(
    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& dzmp_dq,
    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& dzmp_dqd,
    const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& dzmp_dqdd,
    const SupportLegJointColumns& columns, SupportLegZmpDerivatives<Scalar>& derivatives) noexcept {
  const Eigen::Index n = dzmp_dq.cols();
  if (dzmp_dq.rows() != 2 || dzmp_dqd.rows() != 2 || dzmp_dqdd.rows() != 2 || dzmp_dqd.cols() != n ||
      dzmp_dqdd.cols() != n) {
    return Status::DimensionMismatch;
  }
  const Eigen::Index indices[4] = {columns.hip_pitch, columns.ankle_pitch, columns.hip_roll, columns.ankle_roll};
  for (const Eigen::Index index : indices) {
    if (index < 0 || index >= n) {
      return Status::DimensionMismatch;
    }
  }
  SupportLegZmpDerivatives<Scalar> picked;
  typename SupportLegZmpDerivatives<Scalar>::JointColumns* targets[4] = {&picked.hip_pitch, &picked.ankle_pitch,
                                                                          &picked.hip_roll, &picked.ankle_roll};
  for (int joint = 0; joint < 4; ++joint) {
    targets[joint]->col(0) = dzmp_dq.col(indices[joint]);
    targets[joint]->col(1) = dzmp_dqd.col(indices[joint]);
    targets[joint]->col(2) = dzmp_dqdd.col(indices[joint]);
    if (!targets[joint]->allFinite()) {
      return Status::InvalidInput;
    }
  }
  derivatives = picked;
  return Status::Ok;
}

}  // namespace kickdyn
