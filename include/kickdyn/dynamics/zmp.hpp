/// @file zmp.hpp
/// The zero-moment point on the support sole plane from the ground wrench, and its validity test.
///
/// p_x = −τ_y / f_z, p_y = τ_x / f_z [m] in the sole frame, for the ground-on-robot wrench about the sole origin
/// (docs/conventions.md). When f_z is not clearly positive (the ground would have to pull) there is no ZMP: the call
/// returns Status::NoGroundContact and the ZMP is NaN.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/dynamics/ground_wrench.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/status.hpp"

#include <limits>

namespace kickdyn {

template <typename Scalar>
struct ZmpSettings {
  /// Gravity in the sole frame [m/s²].
  Eigen::Matrix<Scalar, 3, 1> gravity = standardGravity<Scalar>();
  /// The ZMP is valid only for f_z > ratio · m·|g| (the robot's weight).
  Scalar min_vertical_force_ratio = Scalar(0.01);
};

/// ratio · m·|g| [N], the smallest vertical ground force with a valid ZMP.
template <typename Scalar>
Scalar minimumVerticalForce(const Model<Scalar>& model, const ZmpSettings<Scalar>& settings) noexcept {
  return settings.min_vertical_force_ratio * model.totalMass() * settings.gravity.norm();
}

namespace detail {
template <typename Scalar>
Scalar quietNaN() noexcept {
  return Scalar(std::numeric_limits<typename Eigen::NumTraits<Scalar>::Real>::quiet_NaN());
}
}  // namespace detail

/// The ZMP of `wrench`; NoGroundContact (ZMP = NaN) unless f_z > min_vertical_force [N].
// Wenk & Röfer 2014, eq. (8)
template <typename Scalar>
Status zmpFromWrench(const GroundWrench<Scalar>& wrench, const Scalar& min_vertical_force,
                     Eigen::Matrix<Scalar, 2, 1>& zmp) noexcept {
  if (!(wrench.force(2) > min_vertical_force)) {
    zmp.setConstant(detail::quietNaN<Scalar>());
    return Status::NoGroundContact;
  }
  zmp(0) = -wrench.moment(1) / wrench.force(2);
  zmp(1) = wrench.moment(0) / wrench.force(2);
  return Status::Ok;
}

/// Ground wrench and ZMP for the joint motion (q, q̇, q̈).
// Wenk & Röfer 2014, eq. (8)
template <typename Scalar>
Status computeZmp(const Model<Scalar>& model, Workspace<Scalar>& workspace, const detail::ConstVectorRef<Scalar>& q,
                  const detail::ConstVectorRef<Scalar>& qd, const detail::ConstVectorRef<Scalar>& qdd,
                  const ZmpSettings<Scalar>& settings, GroundWrench<Scalar>& wrench,
                  Eigen::Matrix<Scalar, 2, 1>& zmp) noexcept {
  if (!isFinite(settings.min_vertical_force_ratio)) {
    return Status::InvalidInput;
  }
  const Status status = computeGroundWrench(model, workspace, q, qd, qdd, wrench, settings.gravity);
  if (status != Status::Ok) {
    return status;
  }
  return zmpFromWrench(wrench, minimumVerticalForce(model, settings), zmp);
}

}  // namespace kickdyn
