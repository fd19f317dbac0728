/// @file com_ik.hpp
/// Wenk & Röfer's numerical method (Sect. 3.3): move the NAO's torso relative to its support foot, by the support
/// leg's joints, until the COM reaches the position the balancer demands, while the kick leg is re-solved
/// analytically every iteration so that the kick foot keeps its demanded pose relative to the support foot.
///
/// Frames and units: the Model is rooted at the support sole (`l_sole` or `r_sole`, MimicHandling::Coupled), whose
/// frame is the world here; every demand is in it [m], [rad]. q holds all Model coordinates; only the six support-leg
/// coordinates (HipYawPitch, shared with the kick leg, HipRoll … AnkleRoll) and the kick leg's five others are
/// written, the arms and head stay as given.
///
/// Unknowns: the six support-leg angles q_s. Tasks, weighted: COM (x, y) — the balancer's demand —, COM height z,
/// and the torso orientation (rotation vector of sole_R_torso,d · sole_R_torsoᵀ). The kick leg follows from
/// nao::LegIk with the support leg's HipYawPitch (the coupled joint): kick-sole position and sole normal exact, its
/// heading about the normal as the coupling leaves it; with ComIkSettings::kick_heading_task (kickdyn's) the heading
/// is a task instead of the torso's yaw, which is then left free (docs/kinematics.md, "Kick heading as a task").
/// The Jacobian of the tasks is exact for this closed chain: J_c = ∂c/∂q_s + ∂c/∂q_k · ∂q_k/∂q_s, with ∂q_k/∂q_s
/// from keeping the kick sole's position and normal fixed (5 × 5 solve). Each iteration takes one damped
/// least-squares step Δq_s = Jᵀ(J Jᵀ + λ² 1)⁻¹ e on the weighted system, with joints that would leave their limits
/// held at the limit (their columns removed) and the step bounded.
///
/// With ComIkDemand::relieve_kick_ankle_roll the kick leg tracks the demanded ankle point and lets the sole roll where
/// its plane needs more ankle roll than the joint has (LegIk's AnkleRollRelief; the engine's 80° kicks). The
/// Jacobian still holds the sole's normal fixed: the roll turns only the foot about the ankle, a small share of the
/// COM.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/kinematics/com_jacobian.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/kinematics/nao_leg_ik.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/spatial/transform.hpp"
#include "kickdyn/status.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace kickdyn::nao {

/// Configuration of ComIk. Defaults: the tolerances suit the scalar (double: sub-micrometre; float: its precision).
template <typename Scalar>
struct ComIkSettings {
  static constexpr bool kDouble = std::is_same<Scalar, double>::value;
  int max_iterations = 20;                               ///< bound on the damped least-squares steps
  Scalar com_tolerance = Scalar(kDouble ? 1e-9 : 2e-5);  ///< [m] horizontal COM error and height error for Ok
  Scalar orientation_tolerance = Scalar(kDouble ? 1e-8 : 2e-4);  ///< [rad] torso orientation error for Ok
  Scalar height_weight = Scalar(1);        ///< weight of the COM height against the horizontal COM (0: height free)
  Scalar orientation_weight = Scalar(0.1);  ///< [m/rad] weight of the torso orientation against the COM
  Scalar damping = Scalar(1e-4);           ///< λ [m] of the damped least squares
  Scalar max_step = Scalar(0.3);           ///< [rad] largest change of one support-leg angle per iteration
  /// The kick sole's heading about its normal is a task in place of the torso's turn about the vertical (the
  /// support sole's z): the coupled HipYawPitch then serves the kick foot, and the torso's yaw is left free.
  bool kick_heading_task = false;
};

/// What the balancer and the kick-foot trajectory demand, all in the support sole frame.
template <typename Scalar>
struct ComIkDemand {
  Eigen::Matrix<Scalar, 3, 1> com = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< COM [m]: x, y demanded, z the height
  Eigen::Matrix<Scalar, 3, 3> sole_R_torso = Eigen::Matrix<Scalar, 3, 3>::Identity();  ///< torso orientation
  PluckerTransform<Scalar> sole_X_kick_sole;  ///< pose of the kick foot's sole [m]
  /// Let the kick sole roll about its x axis through the ankle where its plane needs more ankle roll than the
  /// limits give (LegIk's AnkleRollRelief): the kick leg then tracks the demanded ankle
  /// point (sole_X_kick_sole's origin + FootHeight along its normal) with the rolled sole.
  bool relieve_kick_ankle_roll = false;
  AnkleRollRelief<Scalar> kick_ankle_roll_relief;
};

/// Outcome of one solve; errors are those of the returned (best) iterate.
template <typename Scalar>
struct ComIkResult {
  Status status = Status::NotConverged;
  int iterations = 0;                         ///< damped least-squares steps taken
  Scalar com_error = Scalar(0);               ///< [m] horizontal distance of the COM from the demand
  Scalar height_error = Scalar(0);            ///< [m] |c_z − c_z,d|
  Scalar orientation_error = Scalar(0);       ///< [rad] angle between torso and demanded torso orientation
  Scalar kick_position_error = Scalar(0);     ///< [m] kick-sole origin from its demand (0 unless unreachable);
                                              ///< with relieve_kick_ankle_roll the ankle point from its demand
  Scalar kick_sole_roll = Scalar(0);          ///< [rad] the kick sole's roll about its x axis (AnkleRollRelief)
  /// [m] where the (rolled) kick sole's origin is demanded: sole_X_kick_sole's origin, or with the relief the
  /// demanded ankle point less FootHeight along the rolled sole's normal
  Eigen::Matrix<Scalar, 3, 1> kick_sole_demand = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Scalar kick_heading_error = Scalar(0);      ///< [rad] turn of the kick sole about its normal (HipYawPitch coupling)
  Status kick_leg_status = Status::Ok;        ///< LegIk's status for the kick leg at the returned iterate
  Eigen::Matrix<Scalar, 3, 1> com = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< [m] COM of the returned iterate
};

/// The solver for one support side; holds index maps and every buffer (allocation-free after construction).
template <typename Scalar>
class ComIk {
 public:
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// `model` must be built from `description`, rooted at `l_sole` or `r_sole`, with MimicHandling::Coupled.
  /// Throws std::invalid_argument naming what does not fit (root, mimic handling, joints, bad settings).
  ComIk(const RobotDescription& description, const Model<Scalar>& model, const ComIkSettings<Scalar>& settings = {})
      : support_side_(supportSide(model)),
        support_leg_(description, support_side_),
        kick_leg_(description, support_side_ == Side::Left ? Side::Right : Side::Left),
        settings_(settings),
        com_jacobian_(model),
        best_q_(model.numCoordinates()),
        coordinate_count_(model.numCoordinates()) {
    if (model.mimicHandling() != MimicHandling::Coupled) {
      throw std::invalid_argument("kickdyn::nao::ComIk: the model must couple the HipYawPitch joints "
                                  "(MimicHandling::Coupled)");
    }
    if (settings.max_iterations < 0 || !(settings.com_tolerance > Scalar(0)) ||
        !(settings.orientation_tolerance > Scalar(0)) || !(settings.height_weight >= Scalar(0)) ||
        !(settings.orientation_weight >= Scalar(0)) || !(settings.damping >= Scalar(0)) ||
        !(settings.max_step > Scalar(0))) {
      throw std::invalid_argument("kickdyn::nao::ComIk: settings need max_iterations >= 0, positive tolerances and "
                                  "max_step, non-negative weights and damping");
    }
    for (std::size_t j = 0; j < 6; ++j) {
      support_body_[j] = requireBody(model, support_leg_.jointNames()[j]);
      kick_body_[j] = requireBody(model, kick_leg_.jointNames()[j]);
      support_coordinate_[j] = model.body(support_body_[j]).coordinate;
      kick_coordinate_[j] = model.body(kick_body_[j]).coordinate;
      for (Eigen::Index body : {support_body_[j], kick_body_[j]}) {
        if (model.body(body).multiplier != Scalar(1) || model.body(body).offset != Scalar(0)) {
          throw std::invalid_argument("kickdyn::nao::ComIk: joint '" + model.body(body).joint_name +
                                      "' must be its coordinate (multiplier 1, offset 0)");
        }
      }
    }
    if (kick_coordinate_[0] != support_coordinate_[0]) {
      throw std::invalid_argument("kickdyn::nao::ComIk: the two HipYawPitch joints must share one coordinate");
    }
    torso_link_ = model.requireLink("torso");
    kick_sole_link_ = model.requireLink(support_side_ == Side::Left ? "r_sole" : "l_sole");
    if (model.links()[static_cast<std::size_t>(torso_link_)].body != support_body_[0]) {
      throw std::invalid_argument("kickdyn::nao::ComIk: the torso must ride on the support HipYawPitch body");
    }
    torso_chain_ = chainToRoot(model, support_body_[0]);
    for (Eigen::Index body = 1; body < model.numBodies(); ++body) {
      if (std::find(torso_chain_.begin(), torso_chain_.end(), body) == torso_chain_.end()) {
        off_torso_chain_.push_back(body);
      }
    }
    best_q_.setZero();
  }

  Side supportSide() const noexcept { return support_side_; }
  const LegIk<Scalar>& kickLeg() const noexcept { return kick_leg_; }
  const LegIk<Scalar>& supportLeg() const noexcept { return support_leg_; }
  const ComIkSettings<Scalar>& settings() const noexcept { return settings_; }

  /// From the initial guess q (current angles; arms and head as they are), move the support leg and re-solve the
  /// kick leg until the COM meets `demand`; q receives the best iterate (smallest weighted task error). Ok when
  /// COM, height and orientation are within tolerance and the kick leg reached its pose; Unreachable when the kick
  /// leg could not (its angles clamped); NotConverged when the iteration bound came first. On return the workspace
  /// holds the poses of q. InvalidInput / DimensionMismatch leave q untouched.
  // Wenk & Röfer 2014, Sect. 3.3 (torso moved so that the COM meets the cart-table demand)
  Status solve(const Model<Scalar>& model, Workspace<Scalar>& workspace, const ComIkDemand<Scalar>& demand,
               Eigen::Ref<VectorX> q, ComIkResult<Scalar>& result) noexcept {
    result = ComIkResult<Scalar>();
    if (q.size() != coordinate_count_ || model.numCoordinates() != coordinate_count_ ||
        static_cast<Eigen::Index>(workspace.bodies.size()) != model.numBodies()) {
      result.status = Status::DimensionMismatch;
      return result.status;
    }
    if (!allFinite(q) || !allFinite(demand.com) || !isRotation(demand.sole_R_torso) ||
        !isRotation(demand.sole_X_kick_sole.rotation) || !allFinite(demand.sole_X_kick_sole.translation)) {
      result.status = Status::InvalidInput;
      return result.status;
    }
    Scalar best_cost = std::numeric_limits<Scalar>::infinity();
    ComIkResult<Scalar> best;
    Vector6 error;
    bool workspace_holds_best = false;  // the poses of the last evaluate() are those of best_q_
    for (int iteration = 0;; ++iteration) {
      const ComIkResult<Scalar> current = evaluate(model, workspace, demand, q, error);
      const Scalar cost = error.squaredNorm();
      workspace_holds_best = cost < best_cost;
      if (workspace_holds_best) {
        best_cost = cost;
        best = current;
        best_q_ = q;
      }
      const bool converged = current.com_error <= settings_.com_tolerance &&
                             current.height_error <= settings_.com_tolerance &&
                             current.orientation_error <= settings_.orientation_tolerance;
      if (converged || iteration >= settings_.max_iterations) {
        if (converged) {
          best = current;
          best_q_ = q;
          workspace_holds_best = true;
        }
        best.iterations = iteration;
        best.status = best.kick_leg_status != Status::Ok ? Status::Unreachable
                                                         : (converged ? Status::Ok : Status::NotConverged);
        break;
      }
      step(model, workspace, error, q);
    }
    q = best_q_;
    if (!workspace_holds_best) {
      static_cast<void>(computeForwardKinematics(model, workspace, q));
    }
    if (!allFinite(q)) {  // cannot happen with finite input; keeps the no-NaN promise unconditional
      result.status = Status::InvalidInput;
      return result.status;
    }
    result = best;
    return result.status;
  }

 private:
  static Side supportSide(const Model<Scalar>& model) {
    if (model.rootLink() == "l_sole") {
      return Side::Left;
    }
    if (model.rootLink() == "r_sole") {
      return Side::Right;
    }
    throw std::invalid_argument("kickdyn::nao::ComIk: the model is rooted at '" + model.rootLink() +
                                "', not at a support sole (l_sole or r_sole)");
  }

  static Eigen::Index requireBody(const Model<Scalar>& model, const std::string& joint) {
    const auto body = model.bodyOfJoint(joint);
    if (!body) {
      throw std::invalid_argument("kickdyn::nao::ComIk: the model has no joint '" + joint + "'");
    }
    return *body;
  }

  static bool isRotation(const Matrix3& rotation) noexcept {
    using std::sqrt;
    return allFinite(rotation) &&
           (rotation.transpose() * rotation - Matrix3::Identity()).cwiseAbs().maxCoeff() <=
               sqrt(Eigen::NumTraits<Scalar>::epsilon()) &&
           rotation.determinant() > Scalar(0);
  }

  /// Rotation vector of a_R_b (angle · axis).
  static Vector3 rotationVector(const Matrix3& rotation) noexcept {
    const Eigen::AngleAxis<Scalar> angle_axis(rotation);
    return angle_axis.angle() * angle_axis.axis();
  }

  /// Re-solves the kick leg for the support leg in q, then the poses and the weighted task error e (6).
  ComIkResult<Scalar> evaluate(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                               const ComIkDemand<Scalar>& demand, Eigen::Ref<VectorX> q, Vector6& error) noexcept {
    ComIkResult<Scalar> result;
    static_cast<void>(computeChainPoses(model, workspace, q, torso_chain_));  // the torso rides on the support leg
    const PluckerTransform<Scalar> sole_X_torso = linkPose(model, workspace, torso_link_);
    const PluckerTransform<Scalar> torso_X_kick = sole_X_torso.inverse() * demand.sole_X_kick_sole;
    LegAngles<Scalar> kick_angles;
    result.kick_leg_status =
        demand.relieve_kick_ankle_roll
            ? kick_leg_.solve(torso_X_kick, q(kick_coordinate_[0]), demand.kick_ankle_roll_relief, kick_angles,
                              result.kick_sole_roll)
            : kick_leg_.solve(torso_X_kick, q(kick_coordinate_[0]), kick_angles);
    if (result.kick_leg_status == Status::InvalidInput) {
      kick_angles.setZero();  // only for a non-orthonormal torso pose after rounding; keeps the iterate finite
    }
    for (std::size_t j = 1; j < 6; ++j) {
      q(kick_coordinate_[j]) = kick_angles(static_cast<Eigen::Index>(j));
    }
    static_cast<void>(computeChainPoses(model, workspace, q, off_torso_chain_));  // the chain's poses stand
    const Vector3 com = centerOfMass(model, workspace);
    result.com = com;
    const PluckerTransform<Scalar> torso = linkPose(model, workspace, torso_link_);
    const PluckerTransform<Scalar> kick = linkPose(model, workspace, kick_sole_link_);
    const Vector3 com_error = demand.com - com;
    Vector3 orientation_error = rotationVector(demand.sole_R_torso * torso.rotation.transpose());
    const Matrix3 turn = demand.sole_X_kick_sole.rotation.transpose() * kick.rotation;
    const Scalar heading = std::atan2(turn(1, 0) - turn(0, 1), turn(0, 0) + turn(1, 1));
    if (settings_.kick_heading_task) {
      orientation_error.z() = Scalar(0);
    }
    error.template head<2>() = com_error.template head<2>();
    error(2) = settings_.height_weight * com_error.z();
    error.template tail<3>() = settings_.orientation_weight * orientation_error;
    if (settings_.kick_heading_task) {
      error(5) = -settings_.orientation_weight * heading;
    }
    result.com_error = com_error.template head<2>().norm();
    result.height_error = std::abs(com_error.z());
    result.orientation_error = settings_.kick_heading_task
                                   ? std::max(orientation_error.norm(), std::abs(heading))
                                   : orientation_error.norm();
    result.kick_sole_demand = demand.sole_X_kick_sole.translation;
    if (demand.relieve_kick_ankle_roll) {
      const Vector3 ankle = demand.sole_X_kick_sole.translation +
                            demand.sole_X_kick_sole.rotation.col(2) * kick_leg_.footHeight();
      result.kick_sole_demand = ankle - kick.rotation.col(2) * kick_leg_.footHeight();
    }
    result.kick_position_error = (kick.translation - result.kick_sole_demand).norm();
    result.kick_heading_error = std::abs(heading);
    return result;
  }

  /// One damped least-squares step on the support leg, from the poses evaluate() left in the workspace.
  void step(const Model<Scalar>& model, const Workspace<Scalar>& workspace, const Vector6& error,
            Eigen::Ref<VectorX> q) noexcept {
    centerOfMassJacobian(model, workspace, com_jacobian_);
    // The kick sole's motion per unit joint rate, in the kick-sole frame: origin velocity (3) and angular velocity
    // (3). Rows 0-4 (all but the turn about the sole's normal) are the constraint the kick-leg IK keeps; row 5 is
    // the heading's rate (kick_heading_task).
    const PluckerTransform<Scalar> kick = linkPose(model, workspace, kick_sole_link_);
    Matrix6 constraint_support = Matrix6::Zero();
    Eigen::Matrix<Scalar, 6, 5> constraint_kick = Eigen::Matrix<Scalar, 6, 5>::Zero();
    Eigen::Matrix<Scalar, 3, 6> torso_rotation = Eigen::Matrix<Scalar, 3, 6>::Zero();
    auto constraintColumn = [&](Eigen::Index body) {
      const BodyState<Scalar>& state = workspace.bodies[static_cast<std::size_t>(body)];
      const Vector3 axis = state.sole_R_body.col(2);
      Vector6 column;
      column.template head<3>() = kick.rotation.transpose() * axis.cross(kick.translation - state.sole_p_body);
      column.template tail<3>() = kick.rotation.transpose() * axis;
      return column;
    };
    for (std::size_t j = 0; j < 6; ++j) {
      constraint_support.col(static_cast<Eigen::Index>(j)) += constraintColumn(support_body_[j]);
      torso_rotation.col(static_cast<Eigen::Index>(j)) =
          workspace.bodies[static_cast<std::size_t>(support_body_[j])].sole_R_body.col(2);
    }
    constraint_support.col(0) += constraintColumn(kick_body_[0]);  // the coupled HipYawPitch turns both hips
    for (std::size_t j = 1; j < 6; ++j) {
      constraint_kick.col(static_cast<Eigen::Index>(j) - 1) = constraintColumn(kick_body_[j]);
    }
    // ∂q_k/∂q_s = −C_k⁻¹ C_s keeps the kick sole in place (the analytic kick-leg IK's invariant).
    // Column by column: the vector solves stay small fixed-size loops (a matrix right-hand side takes Eigen's
    // blocked triangular solver).
    const Eigen::PartialPivLU<Eigen::Matrix<Scalar, 5, 5>> constraint_kick_lu(constraint_kick.template topRows<5>());
    Eigen::Matrix<Scalar, 5, 6> dkick_dsupport;
    for (Eigen::Index j = 0; j < 6; ++j) {
      dkick_dsupport.col(j) = -constraint_kick_lu.solve(constraint_support.col(j).template head<5>().eval());
    }
    Eigen::Matrix<Scalar, 3, 6> com_support;
    Eigen::Matrix<Scalar, 3, 5> com_kick;
    for (std::size_t j = 0; j < 6; ++j) {
      com_support.col(static_cast<Eigen::Index>(j)) = com_jacobian_.dcom_dq.col(support_coordinate_[j]);
      if (j >= 1) {
        com_kick.col(static_cast<Eigen::Index>(j) - 1) = com_jacobian_.dcom_dq.col(kick_coordinate_[j]);
      }
    }
    Matrix6 jacobian;
    jacobian.template topRows<3>() = com_support + com_kick * dkick_dsupport;
    jacobian.row(2) *= settings_.height_weight;
    jacobian.template bottomRows<3>() = settings_.orientation_weight * torso_rotation;
    if (settings_.kick_heading_task) {
      // The kick sole turns about its normal with every joint between the two soles, the kick leg's following the
      // support leg's by ∂q_k/∂q_s.
      jacobian.row(5) = settings_.orientation_weight *
                        (constraint_support.row(5) + constraint_kick.row(5) * dkick_dsupport);
    }
    if (!allFinite(jacobian)) {
      return;  // a singular kick leg (straight knee): hold this iterate
    }
    // Active set: a joint that would cross its limit is put on it and its column dropped, then the step is redone.
    std::array<bool, 6> held{};
    Vector6 held_value = Vector6::Zero();
    Vector6 delta = Vector6::Zero();
    const Scalar damping2 = settings_.damping * settings_.damping;
    for (int pass = 0; pass < 6; ++pass) {
      Matrix6 active = jacobian;
      for (std::size_t j = 0; j < 6; ++j) {
        if (held[j]) {
          active.col(static_cast<Eigen::Index>(j)).setZero();
        }
      }
      const Matrix6 normal = active * active.transpose() + damping2 * Matrix6::Identity();
      delta.noalias() = active.transpose() * normal.ldlt().solve(error);
      const Scalar largest = delta.cwiseAbs().maxCoeff();
      if (largest > settings_.max_step) {
        delta *= settings_.max_step / largest;
      }
      bool changed = false;
      for (std::size_t j = 0; j < 6; ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        const Scalar next = q(support_coordinate_[j]) + delta(jj);
        if (!held[j] && (next < support_leg_.lowerLimits()(jj) || next > support_leg_.upperLimits()(jj))) {
          held[j] = true;
          held_value(jj) = next < support_leg_.lowerLimits()(jj) ? support_leg_.lowerLimits()(jj)
                                                                 : support_leg_.upperLimits()(jj);
          changed = true;
        }
      }
      if (!changed) {
        break;
      }
    }
    for (std::size_t j = 0; j < 6; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      q(support_coordinate_[j]) = held[j] ? held_value(jj) : q(support_coordinate_[j]) + delta(jj);
    }
  }

  Side support_side_;
  LegIk<Scalar> support_leg_;
  LegIk<Scalar> kick_leg_;
  ComIkSettings<Scalar> settings_;
  CenterOfMassJacobian<Scalar> com_jacobian_;
  VectorX best_q_;
  Eigen::Index coordinate_count_;
  std::array<Eigen::Index, 6> support_body_{};
  std::array<Eigen::Index, 6> kick_body_{};
  std::array<Eigen::Index, 6> support_coordinate_{};
  std::array<Eigen::Index, 6> kick_coordinate_{};
  Eigen::Index torso_link_ = 0;
  Eigen::Index kick_sole_link_ = 0;
  std::vector<Eigen::Index> torso_chain_;      // root to the torso's body: the support leg
  std::vector<Eigen::Index> off_torso_chain_;  // every other body (kick leg, arms, head)
};

}  // namespace kickdyn::nao
