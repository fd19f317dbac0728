/// @file zmp_derivatives.hpp
/// Analytic derivatives of the ground wrench and the ZMP with respect to every coordinate's angle, rate and
/// acceleration, in one forward and one backward pass over the tree (O(n), no finite differences).
///
/// Layout: the wrench derivatives are 6×n with rows (τ_x, τ_y, τ_z, f_x, f_y, f_z) (Featherstone order, sole frame,
/// moment about the sole origin); the ZMP derivatives are 2×n with rows (p_x, p_y). Column j is coordinate j of the
/// Model (for a coupled mimic joint its contribution is added to the column of the joint it follows, times the
/// multiplier). Units: per rad, per rad/s, per rad/s².
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/dynamics/ground_wrench.hpp"
#include "kickdyn/dynamics/wrench_derivative_pass.hpp"
#include "kickdyn/dynamics/zmp.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/spatial/force.hpp"
#include "kickdyn/spatial/motion.hpp"
#include "kickdyn/status.hpp"

namespace kickdyn {

/// Result buffers of computeZmpDerivatives, sized for one Model in the constructor.
template <typename Scalar>
class ZmpDerivatives {
 public:
  using WrenchJacobian = Eigen::Matrix<Scalar, 6, Eigen::Dynamic>;
  using ZmpJacobian = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;

  explicit ZmpDerivatives(const Model<Scalar>& model)
      : dwrench_dq(6, model.numCoordinates()),
        dwrench_dqd(6, model.numCoordinates()),
        dwrench_dqdd(6, model.numCoordinates()),
        dzmp_dq(2, model.numCoordinates()),
        dzmp_dqd(2, model.numCoordinates()),
        dzmp_dqdd(2, model.numCoordinates()) {
    dwrench_dq.setZero();
    dwrench_dqd.setZero();
    dwrench_dqdd.setZero();
    dzmp_dq.setZero();
    dzmp_dqd.setZero();
    dzmp_dqdd.setZero();
  }

  GroundWrench<Scalar> wrench;                                      ///< the ground wrench itself
  Eigen::Matrix<Scalar, 2, 1> zmp = Eigen::Matrix<Scalar, 2, 1>::Zero();  ///< [m], NaN without ground contact
  WrenchJacobian dwrench_dq;    ///< ∂(τ; f)/∂q
  WrenchJacobian dwrench_dqd;   ///< ∂(τ; f)/∂q̇
  WrenchJacobian dwrench_dqdd;  ///< ∂(τ; f)/∂q̈
  ZmpJacobian dzmp_dq;          ///< ∂p/∂q [m/rad], NaN without ground contact
  ZmpJacobian dzmp_dqd;         ///< ∂p/∂q̇
  ZmpJacobian dzmp_dqdd;        ///< ∂p/∂q̈
};

/// Result buffers of the ZMP-only computeZmpDerivatives: the wrench, the ZMP and its 2×n derivatives, without the
/// 6×n wrench derivatives (which that call does not form). Sized for one Model in the constructor.
template <typename Scalar>
class ZmpOnlyDerivatives {
 public:
  using ZmpJacobian = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;

  explicit ZmpOnlyDerivatives(const Model<Scalar>& model)
      : dzmp_dq(2, model.numCoordinates()), dzmp_dqd(2, model.numCoordinates()), dzmp_dqdd(2, model.numCoordinates()) {
    dzmp_dq.setZero();
    dzmp_dqd.setZero();
    dzmp_dqdd.setZero();
  }

  GroundWrench<Scalar> wrench;                                      ///< the ground wrench itself
  Eigen::Matrix<Scalar, 2, 1> zmp = Eigen::Matrix<Scalar, 2, 1>::Zero();  ///< [m], NaN without ground contact
  ZmpJacobian dzmp_dq;    ///< ∂p/∂q [m/rad], NaN without ground contact
  ZmpJacobian dzmp_dqd;   ///< ∂p/∂q̇
  ZmpJacobian dzmp_dqdd;  ///< ∂p/∂q̈
};

namespace detail {

/// The checks both computeZmpDerivatives overloads make before their passes: the motion (checkMotion), the result
/// buffers' sizes (`result_sized`) and the workspace, the settings.
template <typename Scalar>
Status checkDerivativeInputs(const Model<Scalar>& model, const Workspace<Scalar>& workspace,
                             const ConstVectorRef<Scalar>& q, const ConstVectorRef<Scalar>& qd,
                             const ConstVectorRef<Scalar>& qdd, const ZmpSettings<Scalar>& settings,
                             bool result_sized) noexcept {
  const Status input_status = checkMotion(model, q, qd, qdd);
  if (input_status != Status::Ok) {
    return input_status;
  }
  if (!result_sized || static_cast<Eigen::Index>(workspace.body_frame.size()) != model.numBodies()) {
    return Status::DimensionMismatch;
  }
  if (!allFiniteScalars(settings.gravity) || !isFinite(settings.min_vertical_force_ratio)) {
    return Status::InvalidInput;
  }
  return Status::Ok;
}

/// ∂p/∂x from ∂W/∂x by the quotient rule: ∂p_x = −(∂τ_y + p_x ∂f_z)/f_z, ∂p_y = (∂τ_x − p_y ∂f_z)/f_z.
// Wenk & Röfer 2014, eq. (10)
template <typename Scalar>
void zmpJacobianFromWrenchJacobian(const Eigen::Matrix<Scalar, 6, Eigen::Dynamic>& dwrench,
                                   const Eigen::Matrix<Scalar, 2, 1>& zmp, const Scalar& inverse_fz,
                                   Eigen::Matrix<Scalar, 2, Eigen::Dynamic>& dzmp) noexcept {
  for (Eigen::Index j = 0; j < dwrench.cols(); ++j) {
    dzmp(0, j) = -(dwrench(1, j) + zmp(0) * dwrench(5, j)) * inverse_fz;
    dzmp(1, j) = (dwrench(0, j) - zmp(1) * dwrench(5, j)) * inverse_fz;
  }
}

}  // namespace detail

/// Ground wrench, ZMP and all their first derivatives for the joint motion (q, q̇, q̈).
///
/// Per joint j with axis S_j, u_j = S_j × v_j and the subtree sums I^c, İ^c, h^c, F (kickdyn ZMP-derivative note,
/// eqs. (D1)–(D3)):
///   ∂W/∂θ̈_j = I^c S,   ∂W/∂θ̇_j = İ^c S − 2 I^c u + S ×* h^c,
///   ∂W/∂θ_j = S ×* F − I^c (S × a_j − u × v_j) − u ×* h^c − İ^c u.
/// Returns Ok, or NoGroundContact (wrench and its derivatives valid, ZMP and its derivatives NaN), or an input error.
// Wenk & Röfer 2014, eqs. (9), (10); kickdyn ZMP-derivative note, Sects. 3–5
template <typename Scalar>
KICKDYN_FLATTEN Status computeZmpDerivatives(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                             const detail::ConstVectorRef<Scalar>& q, const detail::ConstVectorRef<Scalar>& qd,
                             const detail::ConstVectorRef<Scalar>& qdd, const ZmpSettings<Scalar>& settings,
                             ZmpDerivatives<Scalar>& result) noexcept {
  const bool sized = result.dwrench_dq.cols() == model.numCoordinates() &&
                     result.dzmp_dq.cols() == model.numCoordinates();
  const Status input_status = detail::checkDerivativeInputs(model, workspace, q, qd, qdd, settings, sized);
  if (input_status != Status::Ok) {
    return input_status;
  }
  detail::wrenchDerivativePass(model, workspace, q, qd, qdd, settings.gravity, result.dwrench_dq, result.dwrench_dqd,
                               result.dwrench_dqdd, result.wrench.moment, result.wrench.force);

  const Status zmp_status = zmpFromWrench(result.wrench, minimumVerticalForce(model, settings), result.zmp);
  if (zmp_status != Status::Ok) {
    result.dzmp_dq.setConstant(detail::quietNaN<Scalar>());
    result.dzmp_dqd.setConstant(detail::quietNaN<Scalar>());
    result.dzmp_dqdd.setConstant(detail::quietNaN<Scalar>());
    return zmp_status;
  }
  const Scalar inverse_fz = Scalar(1) / result.wrench.force(2);
  detail::zmpJacobianFromWrenchJacobian(result.dwrench_dq, result.zmp, inverse_fz, result.dzmp_dq);
  detail::zmpJacobianFromWrenchJacobian(result.dwrench_dqd, result.zmp, inverse_fz, result.dzmp_dqd);
  detail::zmpJacobianFromWrenchJacobian(result.dwrench_dqdd, result.zmp, inverse_fz, result.dzmp_dqdd);
  return Status::Ok;
}

/// Ground wrench, ZMP and the ZMP's first derivatives only (the rows the ZMP needs, not the 6×n wrench
/// derivatives): the same passes as above, with each joint's columns turned into ZMP columns by the moment about
/// the ZMP (detail::zmpDerivativePass). Same statuses as the full call.
// Wenk & Röfer 2014, eqs. (9), (10); kickdyn ZMP-derivative note, Sects. 3–5
template <typename Scalar>
KICKDYN_FLATTEN Status computeZmpDerivatives(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                             const detail::ConstVectorRef<Scalar>& q,
                                             const detail::ConstVectorRef<Scalar>& qd,
                                             const detail::ConstVectorRef<Scalar>& qdd,
                                             const ZmpSettings<Scalar>& settings,
                                             ZmpOnlyDerivatives<Scalar>& result) noexcept {
  const bool sized = result.dzmp_dq.cols() == model.numCoordinates() &&
                     result.dzmp_dqd.cols() == model.numCoordinates() &&
                     result.dzmp_dqdd.cols() == model.numCoordinates();
  const Status input_status = detail::checkDerivativeInputs(model, workspace, q, qd, qdd, settings, sized);
  if (input_status != Status::Ok) {
    return input_status;
  }
  return detail::zmpDerivativePass(model, workspace, q, qd, qdd, settings.gravity,
                                   minimumVerticalForce(model, settings), result.wrench, result.zmp, result.dzmp_dq,
                                   result.dzmp_dqd, result.dzmp_dqdd);
}

}  // namespace kickdyn

// Both passes compiled once where a program says so (as model.hpp's constructor): with KICKDYN_EXTERN_CORE_DOUBLE or
// _FLOAT a program takes them from the instance library it links (src/precompiled_core.cpp,
// tests/support/core_instance.cpp).
#define KICKDYN_ZMP_DERIVATIVES_INSTANCES(PREFIX, S)                                                                 \
  PREFIX template Status computeZmpDerivatives<S>(const Model<S>&, Workspace<S>&, const detail::ConstVectorRef<S>&,  \
                                                  const detail::ConstVectorRef<S>&, const detail::ConstVectorRef<S>&, \
                                                  const ZmpSettings<S>&, ZmpDerivatives<S>&) noexcept;                \
  PREFIX template Status computeZmpDerivatives<S>(const Model<S>&, Workspace<S>&, const detail::ConstVectorRef<S>&,  \
                                                  const detail::ConstVectorRef<S>&, const detail::ConstVectorRef<S>&, \
                                                  const ZmpSettings<S>&, ZmpOnlyDerivatives<S>&) noexcept;
#ifdef KICKDYN_EXTERN_CORE_DOUBLE
namespace kickdyn {
KICKDYN_ZMP_DERIVATIVES_INSTANCES(extern, double)
}  // namespace kickdyn
#endif
#ifdef KICKDYN_EXTERN_CORE_FLOAT
namespace kickdyn {
KICKDYN_ZMP_DERIVATIVES_INSTANCES(extern, float)
}  // namespace kickdyn
#endif
