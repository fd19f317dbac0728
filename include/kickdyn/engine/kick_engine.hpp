/// @file kick_engine.hpp
/// The NAO kick engine of Wenk & Röfer 2014, Sect. 3: ZMP shifted into the support sole, kick foot moved along its
/// online trajectory while a balancer (LQR, Sect. 3.2, or preview control, Sect. 3.3) keeps the ZMP on its demand,
/// ZMP shifted back; an abort path to a safe stance when balance is lost.
///
/// Frames and units: the model is rooted at the support sole (`l_sole` for a right kick, `r_sole` for a left kick),
/// whose frame is the world; SI units; joint vectors in the model's coordinate order (MimicHandling::Coupled: one
/// HipYawPitch coordinate). Construction may throw std::invalid_argument; start() and update() are noexcept, allocate
/// nothing and take bounded time (fixed iteration bounds, buffers sized at construction).
///
/// Joint-motion estimate used for the ZMP (docs/engine.md): by default the Kalman estimator of Sect. 3.1
/// (SupportLegJointMotionEstimator: the support leg's filter takes the torso gyro); JointEstimateKind::DelayedCommand
/// is the delayed command with backward differences and a low-pass offset. start() re-times the kick-foot trajectory
/// so that the joint rates stay within the velocity limits (segments slowed, the request's T a lower bound; the
/// contact speed lowered only where the joints at the ball need it); a per-cycle rate limit on the commands is the
/// safety net. The kick
/// sole stays flat (the paper's constant foot orientation) except in the wind-up of 80° kicks (KickSoleRoll).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/control/preview_controller.hpp"
#include "kickdyn/control/support_leg_zmp_derivatives.hpp"
#include "kickdyn/control/zmp_lqr_balancer.hpp"
#include "kickdyn/dynamics/zmp.hpp"
#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/engine/engine_config.hpp"
#include "kickdyn/engine/kick_profile.hpp"
#include "kickdyn/engine/kick_reach_search.hpp"
#include "kickdyn/engine/kick_strength.hpp"
#include "kickdyn/engine/support_polygon.hpp"
#include "kickdyn/estimation/support_leg_joint_motion_estimator.hpp"
#include "kickdyn/kick/foot_clearance.hpp"
#include "kickdyn/kick/kick_foot_trajectory.hpp"
#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/kinematics/com_ik.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/robots/nao.hpp"
#include "kickdyn/robots/nao_feet.hpp"
#include "kickdyn/status.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace kickdyn {

template <typename Scalar>
class KickEngine {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Polygon = SupportPolygon<Scalar>;

  /// Throws std::invalid_argument naming the bad value.
  explicit KickEngine(const KickEngineConfig<Scalar>& config);

  // ---- configuration-time helpers -------------------------------------------------------------------------------
  SensorInput<Scalar> makeSensorInput() const {
    SensorInput<Scalar> input;
    input.joint_angles = stance_;
    return input;
  }
  JointCommands<Scalar> makeCommands() const {
    JointCommands<Scalar> commands;
    commands.angles = stance_;
    return commands;
  }

  // ---- per-kick -------------------------------------------------------------------------------------------------
  /// Builds the kick-foot trajectory and the ZMP plan. The request's kick foot must be the engine's. Statuses: those
  /// of KickFootTrajectory::build(); InvalidInput for another foot, a T beyond max_kick_duration or a non-finite
  /// ball; BallOverlapsFoot for a ball on a foot (ballClearance()); FeetCollide/Unreachable from the reach check;
  /// JointRatesExceeded when config().refuse_joint_rate_overrun is set and the re-timed kick's predicted rates still
  /// exceed joint_rate_scale · v_max (jointRatesWithinLimits()); then no kick starts. A steep inward kick
  /// (steepDirection()) is built with config().steep: its λ1, λ2, support-leg margin, target ZMP x and forward lean,
  /// and v capped at steep.max_speed; one pointing at least sole_roll.min_inward_angle inwards (80°) also lets the
  /// kick sole roll where the ankle roll binds (KickSoleRoll, profile().sole_roll). Planning: KickReachSearch
  /// (kick_reach_search.hpp), which also re-times the curve for the joints' velocity limits (joint_rate_scale): the
  /// request's duration T is then a lower bound, trajectory().duration() is what is kicked (kickDuration() adds the
  /// set-down), and the contact speed may be lowered (requestedSpeed() → plannedSpeed(), speedCappedByJointRates()).
  /// The engine must be idle, done or aborted-and-settled.
  Status start(const KickRequest<Scalar>& request) noexcept;

  /// The speeds of the last started kick [m/s] (0 before any). requestedSpeed(): the request's v, capped only by
  /// the profile's max_speed (config().steep.max_speed for a steep kick, a cap the user configured). plannedSpeed():
  /// the v the kicked curve was built for, requestedSpeed() or lower where the joints at the ball needed it
  /// (= trajectory().requestedSpeed(): the speed the trajectory was asked for by start(), not the user's).
  /// trajectory().contactSpeed(): the curve's speed at the ball, plannedSpeed() to 1e-4 unless the reach lowered it
  /// further (trajectory().speedReduced()).
  Scalar requestedSpeed() const noexcept { return requested_speed_; }
  Scalar plannedSpeed() const noexcept { return planned_speed_; }

  /// The last started kick used config().steep (a steep inward kick; its v capped at steep.max_speed).
  bool steepKick() const noexcept { return profile_.steep; }
  /// The profile of the last started kick (kick_profile.hpp).
  const KickProfile<Scalar>& profile() const noexcept { return profile_; }
  /// `direction` (support-sole frame, any length) points at least steep.min_inward_angle from x towards the support
  /// leg, and the steep profile is enabled.
  bool steepDirection(const Vector2& direction) const noexcept { return isSteepDirection(config_, direction); }
  /// How far the strike circle's centre was moved (along the kick direction) for the last started kick [m].
  Scalar strikeCircleShift() const noexcept { return search_.strikeCircleShift(); }
  /// After start() returned Unreachable: the kick-leg joint at (or within reach_joint_margin of) its limit (the
  /// AnkleRoll for a sole roll KickSoleRoll refuses), and when on the last tried curve [s]; nullptr when start()
  /// did not fail on the joint limits.
  const char* reachFailureJoint() const noexcept {
    const int joint = search_.failureJoint();
    return joint < 0 ? nullptr : ik_.kickLeg().jointNames()[static_cast<std::size_t>(joint)].c_str();
  }
  Scalar reachFailureTime() const noexcept { return search_.failureTime(); }
  /// The started kick's largest predicted joint rate as a fraction of joint_rate_scale · v_max (≤ 1 when the
  /// re-timing succeeded), the coordinate where it occurs, the trajectory segment (0 … 4: Δ0 … Δ4, 2 = the ball
  /// segment), and whether start() lowered the contact speed for it (plannedSpeed() < requestedSpeed()).
  /// unretimedJointRateRatio(): the same ratio of the curve with the paper's timing for the request's T and v,
  /// before start() re-timed it. jointRatesWithinLimits(): jointRateRatio() ≤ 1; false when the re-timing's
  /// joint_rate_attempts ran out first (the kick started anyway, its fastest commands held to command_rate_scale ·
  /// v_max by the per-cycle limiter, unless refuse_joint_rate_overrun made start() refuse it; after that refusal
  /// these describe the refused curve).
  Scalar jointRateRatio() const noexcept { return search_.jointRateRatio(); }
  bool jointRatesWithinLimits() const noexcept { return search_.jointRateRatio() <= Scalar(1); }
  const std::string& jointRatePeakCoordinate() const noexcept { return model_.coordinateName(search_.jointRatePeak()); }
  int jointRatePeakSegment() const noexcept { return search_.jointRatePeakSegment(); }
  bool speedCappedByJointRates() const noexcept { return search_.speedCappedByJointRates(); }
  Scalar unretimedJointRateRatio() const noexcept { return search_.unretimedJointRateRatio(); }
  /// The kick sole's closest approach to the support sole while low on the last built curve (foot_clearance.hpp).
  const FootClearance<Scalar>& footClearance() const noexcept { return search_.footClearance(); }
  /// The started kick's largest roll of the kick sole predicted by start() [rad] (0 with the sole flat, KickSoleRoll)
  /// and the rolled sole's lowest point then [m] (+∞ when it never rolled).
  Scalar predictedMaxSoleRoll() const noexcept { return search_.maxSoleRoll(); }
  Scalar predictedRolledSoleFloorClearance() const noexcept { return search_.rolledSoleFloorClearance(); }
  /// The last start()'s ball: the smallest signed distance of its disc (config().ball.ball_diameter / 2) to the
  /// resting kick sole's and the support sole's outlines [m] (< 0: overlapping; foot_clearance.hpp).
  Scalar ballClearance() const noexcept { return ball_clearance_; }
  /// That distance for a ball at `ball` (support-sole frame) [m].
  Scalar ballClearanceOf(const Vector2& ball) const noexcept {
    const Scalar radius = config_.ball.ball_diameter / Scalar(2);
    const nao::Side support_side = config_.kick_foot == KickFoot::Right ? nao::Side::Left : nao::Side::Right;
    const nao::Side kick_side = support_side == nao::Side::Left ? nao::Side::Right : nao::Side::Left;
    const Scalar to_kick_foot = signedDiscPolygonDistance(ball, radius, nao::soleOutline<Scalar>(kick_side),
                                                          Vector2(geometry_.start.template head<2>()));
    const Scalar to_support_foot =
        signedDiscPolygonDistance(ball, radius, nao::soleOutline<Scalar>(support_side), Vector2::Zero().eval());
    return std::min(to_kick_foot, to_support_foot);
  }

  /// start() with the foot speed from a desired ball distance or speed (kick_strength.hpp); request.speed is
  /// replaced, and the trajectory caps it at the reach limit (trajectory().speed()).
  Status start(KickRequest<Scalar> request, const KickStrength<Scalar>& strength) noexcept;

  // ---- per-cycle ------------------------------------------------------------------------------------------------
  /// One motion cycle. Returns Ok, SensorRejected (input ignored, the estimate holds, commands still valid),
  /// BalanceLost / Unreachable (sticky: the engine moves to the safe stance and stays aborted until the next
  /// start()). The commands are always finite and within the joint limits.
  Status update(const SensorInput<Scalar>& input, JointCommands<Scalar>& commands) noexcept;

  // ---- state ----------------------------------------------------------------------------------------------------
  KickPhase phase() const noexcept { return phase_; }
  const KickTelemetry<Scalar>& telemetry() const noexcept { return telemetry_; }
  /// The joint motion of the last update() whose ZMP the engine used: θ [rad], θ̇ [rad/s], θ̈ [rad/s²].
  const VectorX& estimatedAngles() const noexcept { return estimate_q_; }
  const VectorX& estimatedRates() const noexcept { return estimate_qd_; }
  const VectorX& estimatedAccelerations() const noexcept { return estimate_qdd_; }
  /// The largest command step per cycle of each joint: command_rate_scale · v_max · Δt [rad].
  const VectorX& maxCommandStep() const noexcept { return max_command_step_; }
  /// The joints' velocity limits v_max (URDF5; the largest Scalar for a joint without one) [rad/s], model order.
  const VectorX& velocityLimits() const noexcept { return velocity_limit_; }
  /// The Kalman estimator (updated every cycle with JointEstimateKind::Kalman).
  const SupportLegJointMotionEstimator<Scalar>& estimator() const noexcept { return estimator_; }
  const KickFootTrajectory<Scalar>& trajectory() const noexcept { return trajectory_; }
  const Model<Scalar>& model() const noexcept { return model_; }
  const RobotDescription& description() const noexcept { return description_; }
  const KickEngineConfig<Scalar>& config() const noexcept { return config_; }
  const VectorX& stance() const noexcept { return stance_; }
  const Vector3& stanceCom() const noexcept { return stance_com_; }
  const Polygon& singleSupportPolygon() const noexcept { return single_support_; }
  const Polygon& doubleSupportPolygon() const noexcept { return double_support_; }
  /// The polygon the ZMP must stay in during `phase` (the support sole while the kick foot is up).
  const Polygon& supportPolygon(KickPhase phase) const noexcept {
    return phase == KickPhase::Kick ? single_support_ : double_support_;
  }
  Scalar cycleTime() const noexcept { return dt_; }
  int commandDelay() const noexcept { return delay_; }
  Eigen::Index kickLinkIndex() const noexcept { return kick_sole_link_; }
  Eigen::Index torsoLinkIndex() const noexcept { return torso_link_; }
  Scalar shiftDuration() const noexcept { return config_.shift_duration; }
  /// The duration of the started kick's Kick phase [s]: trajectory().duration() (the request's T, or longer where
  /// start() stretched segments to keep the joint rates within joint_rate_scale · v_max: T is a lower bound) plus
  /// the set-down, config().set_down_duration + set_down_hold (0 with the paper's end pose).
  Scalar kickDuration() const noexcept { return kick_duration_; }
  /// When the set-down's vertical descent onto r5 begins, since start() [s]: shift + trajectory().duration().
  Scalar setDownStart() const noexcept { return config_.shift_duration + trajectory_.duration(); }
  /// Shift + kick + return + settle [s].
  Scalar totalDuration() const noexcept {
    return config_.shift_duration + kick_duration_ + config_.return_duration + config_.settle_duration;
  }
  /// The demanded ZMP of cycle k (held at the last value past the plan).
  Vector2 demandedZmp(Eigen::Index k) const noexcept { return plan_.col(std::min(k, plan_length_ - 1)); }
  /// The phase at time t [s] since start() of an undisturbed kick.
  KickPhase phaseAt(Scalar t) const noexcept {
    if (t < config_.shift_duration) return KickPhase::ShiftZmp;
    if (t < config_.shift_duration + kick_duration_) return KickPhase::Kick;
    if (t < config_.shift_duration + kick_duration_ + config_.return_duration) return KickPhase::ReturnZmp;
    return KickPhase::Done;
  }

 private:
  static const KickEngineConfig<Scalar>& validated(const KickEngineConfig<Scalar>& c) {
    auto finite = [](Scalar v) { return std::isfinite(static_cast<double>(v)); };
    auto positive = [&](Scalar v) { return finite(v) && v > Scalar(0); };
    std::string problem;
    if (!positive(c.shift_duration)) problem = "shift_duration must be positive";
    else if (!positive(c.return_duration)) problem = "return_duration must be positive";
    else if (!(c.settle_duration >= Scalar(0))) problem = "settle_duration must be >= 0";
    else if (!positive(c.max_kick_duration) || c.max_kick_duration > Scalar(10)) problem = "max_kick_duration must be in (0, 10] s";
    else if (!(c.set_down_height >= Scalar(0) && c.set_down_height <= Scalar(0.05))) problem = "set_down_height must be in [0, 0.05] m";
    else if (!(c.set_down_duration >= Scalar(0) && c.set_down_duration <= Scalar(2))) problem = "set_down_duration must be in [0, 2] s";
    else if (!(c.set_down_hold >= Scalar(0) && c.set_down_hold <= Scalar(2))) problem = "set_down_hold must be in [0, 2] s";
    else if (c.set_down_height > Scalar(0) && !(c.set_down_duration > Scalar(0))) problem = "a set_down_height needs a positive set_down_duration";
    else if (!(c.kick_torso_pitch >= Scalar(0) && c.kick_torso_pitch <= Scalar(0.6))) problem = "kick_torso_pitch must be in [0, 0.6] rad";
    else if (!(c.kick_torso_roll >= Scalar(0) && c.kick_torso_roll <= Scalar(0.4))) problem = "kick_torso_roll must be in [0, 0.4] rad";
    else if (c.preview_steps < 1 || c.preview_steps > 1000) problem = "preview_steps must be in [1, 1000]";
    else if (c.ik_iterations < 1 || c.ik_iterations > 50) problem = "ik_iterations must be in [1, 50]";
    else if (!(c.joint_rate_scale > Scalar(0) && c.joint_rate_scale <= Scalar(100))) problem = "joint_rate_scale must be in (0, 100]";
    else if (c.joint_rate_attempts < 0 || c.joint_rate_attempts > 100) problem = "joint_rate_attempts must be in [0, 100]";
    else if (!(c.command_rate_scale > Scalar(0) && c.command_rate_scale <= Scalar(100))) problem = "command_rate_scale must be in (0, 100]";
    else if (!(c.reach_joint_margin >= Scalar(0))) problem = "reach_joint_margin must be >= 0";
    else if (!(c.reach_min_knee_bend >= Scalar(0) && c.reach_min_knee_bend < Scalar(1))) problem = "reach_min_knee_bend must be in [0, 1) rad";
    else if (c.reach_attempts < 1 || c.reach_attempts > 100) problem = "reach_attempts must be in [1, 100]";
    else if (!(c.reach_shift >= Scalar(0) && c.reach_shift <= Scalar(0.05))) problem = "reach_shift must be in [0, 0.05] m";
    else if (!(c.offset_filter_gain > Scalar(0) && c.offset_filter_gain <= Scalar(1))) problem = "offset_filter_gain must be in (0, 1]";
    else if (!(c.abort_margin >= Scalar(0))) problem = "abort_margin must be >= 0";
    else if (c.abort_cycles < 1) problem = "abort_cycles must be >= 1";
    else if (!positive(c.max_joint_deviation)) problem = "max_joint_deviation must be positive";
    else if (!positive(c.max_rate_deviation)) problem = "max_rate_deviation must be positive";
    else if (!positive(c.max_gyro_rate)) problem = "max_gyro_rate must be positive";
    else if (!positive(c.abort_duration)) problem = "abort_duration must be positive";
    else if (!(c.sensor_limit_margin >= Scalar(0))) problem = "sensor_limit_margin must be >= 0";
    else if (!c.ball.valid()) problem = "the ball model needs positive masses, diameter, deceleration, e in [0, 1]";
    else if (!(c.ball_foot_clearance >= Scalar(0) && c.ball_foot_clearance <= Scalar(0.05))) problem = "ball_foot_clearance must be in [0, 0.05] m";
    else if (!c.target_zmp.allFinite()) problem = "target_zmp must be finite";
    else if (!(c.steep.min_inward_angle > Scalar(0) && c.steep.min_inward_angle <= Scalar(EIGEN_PI))) problem = "steep.min_inward_angle must be in (0, pi] rad";
    else if (!(finite(c.steep.lambda1) && finite(c.steep.lambda2) && c.steep.lambda1 >= Scalar(0) && c.steep.lambda2 >= Scalar(0) && c.steep.lambda1 + c.steep.lambda2 > Scalar(0))) problem = "steep.lambda1, steep.lambda2 must be finite and >= 0 with a positive sum";
    else if (!(finite(c.steep.support_leg_margin) && c.steep.support_leg_margin >= Scalar(0) && c.steep.support_leg_margin <= Scalar(0.2))) problem = "steep.support_leg_margin must be in [0, 0.2] m";
    else if (!finite(c.steep.target_zmp_x)) problem = "steep.target_zmp_x must be finite";
    else if (!(c.steep.torso_pitch >= Scalar(0) && c.steep.torso_pitch <= Scalar(0.6))) problem = "steep.torso_pitch must be in [0, 0.6] rad";
    else if (!positive(c.steep.max_speed)) problem = "steep.max_speed must be positive";
    else if (!(c.sole_roll.min_inward_angle > Scalar(0) && c.sole_roll.min_inward_angle <= Scalar(EIGEN_PI))) problem = "sole_roll.min_inward_angle must be in (0, pi] rad";
    else if (!positive(c.sole_roll.strike_radius)) problem = "sole_roll.strike_radius must be positive";
    else if (!(finite(c.sole_roll.relief.margin) && c.sole_roll.relief.margin >= Scalar(0) && positive(c.sole_roll.relief.width) && c.sole_roll.relief.margin + c.sole_roll.relief.width <= Scalar(0.3))) problem = "sole_roll.relief needs margin >= 0, width > 0, margin + width <= 0.3 rad";
    else if (!(positive(c.sole_roll.max_roll) && c.sole_roll.max_roll <= Scalar(0.6))) problem = "sole_roll.max_roll must be in (0, 0.6] rad";
    else if (!(finite(c.sole_roll.near_ball_roll) && c.sole_roll.near_ball_roll >= Scalar(0))) problem = "sole_roll.near_ball_roll must be >= 0";
    else if (!(finite(c.sole_roll.floor_clearance) && c.sole_roll.floor_clearance >= Scalar(0))) problem = "sole_roll.floor_clearance must be >= 0";
    else if (!c.geometry.plausible()) problem = "the kick geometry is implausible";
    if (!problem.empty()) {
      throw std::invalid_argument("KickEngine: " + problem);
    }
    return c;
  }
  static nao::ComIkSettings<Scalar> ikSettings(const KickEngineConfig<Scalar>& c) {
    nao::ComIkSettings<Scalar> settings;
    settings.max_iterations = c.ik_iterations;
    settings.kick_heading_task = c.ik_kick_heading_task;
    return settings;
  }
  static PreviewParameters<Scalar> previewParameters(const KickEngineConfig<Scalar>& c, Scalar dt, Scalar height) {
    PreviewParameters<Scalar> p = c.preview;
    p.dt = dt;
    p.com_height = height;
    p.preview_steps = c.preview_steps;
    return p;
  }
  /// KickEngineConfig::estimator with the engine's cycle, limits and support leg. update() hands the estimator the
  /// command that reaches the joints now (from the engine's own buffer, delay 0), so the commanded motion is the
  /// backward differences of the arriving commands: the motion of joints that move to each command in the cycle it
  /// arrives (the NAO's position control, the built-in plant). (The branch wip/kalman-engine-rate-limits measured
  /// the estimator's central stencils around a delayed command there: they put the acceleration a cycle early and
  /// the ZMP of the two definitions differed by up to 0.19 m during the kick.)
  static JointMotionEstimatorConfig estimatorConfig(const KickEngineConfig<Scalar>& c, const Model<Scalar>& model,
                                                    const RobotDescription& robot) {
    JointMotionEstimatorConfig e = c.estimator;
    e.cycle_time = nao::timing(c.version).motion_cycle;
    e.command_delay_cycles = 0;
    e.limit_margin = static_cast<double>(c.sensor_limit_margin);
    e.support_leg = c.kick_foot == KickFoot::Right ? 0 : 1;
    e.lower_limits.clear();
    e.upper_limits.clear();
    for (Eigen::Index i = 0; i < model.numCoordinates(); ++i) {
      const JointDescription* joint = robot.findJoint(model.coordinateName(i));
      e.lower_limits.push_back(joint != nullptr ? joint->lower : -static_cast<double>(EIGEN_PI));
      e.upper_limits.push_back(joint != nullptr ? joint->upper : static_cast<double>(EIGEN_PI));
    }
    return e;
  }
  static ZmpLqrBalancerParameters<Scalar> lqrParameters(const KickEngineConfig<Scalar>& c, Scalar dt) {
    ZmpLqrBalancerParameters<Scalar> p = c.lqr;
    p.dt = dt;
    return p;
  }
  Eigen::Index require(const std::string& joint) const {
    const auto index = model_.coordinateIndex(joint);
    if (!index) {
      throw std::invalid_argument("KickEngine: the model has no joint '" + joint + "'");
    }
    return *index;
  }
  void set(VectorX& q, const std::string& joint, Scalar value) const { q(require(joint)) = value; }
  Eigen::Index cyclesOf(Scalar seconds) const noexcept {
    return static_cast<Eigen::Index>(std::ceil(static_cast<double>(seconds / dt_)));
  }

  /// The safety net: every joint at most command_rate_scale · v_max · Δt from the command sent last cycle.
  void limitCommandRates() noexcept {
    int limited = 0;
    const auto last = sent(0);
    for (Eigen::Index i = 0; i < command_.size(); ++i) {
      const Scalar step = command_(i) - last(i);
      if (step > max_command_step_(i) || step < -max_command_step_(i)) {
        command_(i) = last(i) + (step > Scalar(0) ? max_command_step_(i) : -max_command_step_(i));
        ++limited;
      }
    }
    telemetry_.rate_limited_joints = limited;
  }


  /// What the reach search needs of this engine, for the current profile.
  KickReachContext<Scalar> reachContext() noexcept {
    return KickReachContext<Scalar>{config_,      profile_,    geometry_,       model_,       workspace_,
                                    ik_,          stance_,     stance_com_,     torso_link_,  kick_sole_link_,
                                    kick_columns_, velocity_limit_, dt_};
  }
  /// The COM IK demand of the kick foot at `position` (the sole flat, or allowed to roll by the profile).
  void setKickFoot(const Vector3& position, nao::ComIkDemand<Scalar>& demand) const noexcept {
    setKickFootDemand(config_, profile_, position, demand);
  }

  /// The demanded ZMP: from the stance's COM (between the feet) into the sole, held, back (Wenk & Röfer 2014,
  /// Sect. 3: ZMP moved into the support sole before the kick), with cosine blends.
  void buildPlan() noexcept {
    const Vector2 home = stance_com_.template head<2>();
    const Scalar tr = config_.shift_duration + kick_duration_ + config_.return_duration;
    plan_length_ = std::min<Eigen::Index>(plan_.cols(), cyclesOf(tr + config_.settle_duration) + 1);
    for (Eigen::Index k = 0; k < plan_.cols(); ++k) {
      plan_.col(k) = home + shiftFraction(static_cast<Scalar>(k) * dt_) * (profile_.target_zmp - home);
    }
  }
  /// The torso orientation demanded: `fraction` of the profile's forward lean and lean towards the support side.
  Eigen::Matrix<Scalar, 3, 3> leanedTorso(Scalar fraction) const noexcept { return profile_.leanedTorso(fraction); }
  /// 0 in double support, 1 while the kick foot is up, cosine blends between (the ZMP plan and the torso lean).
  Scalar shiftFraction(Scalar t) const noexcept {
    const Scalar ts = config_.shift_duration;
    const Scalar tk = ts + kick_duration_;
    if (t < ts) return blend(t / ts);
    if (t < tk) return Scalar(1);
    if (t < tk + config_.return_duration) return Scalar(1) - blend((t - tk) / config_.return_duration);
    return Scalar(0);
  }
  static Scalar blend(Scalar x) noexcept {
    return (Scalar(1) - std::cos(Scalar(EIGEN_PI) * x)) / Scalar(2);
  }
  /// The kick foot's demand τ into the Kick phase: the curve (Wenk & Röfer 2014, Sect. 2), whose end r5 start()
  /// raised by set_down_height, then the set-down that extends it: straight down onto the paper's r5 (the rest pose,
  /// geometry_.end) with the quintic 10s³ − 15s⁴ + 6s⁵ (velocity and acceleration 0 at both ends), then held there.
  /// The reach search and the joint-rate re-timing (kick_reach_search.hpp) sample the curve only: the descent runs
  /// straight down from the raised r5 they checked to the rest pose, reachable wherever r5 is, and slow (peak speed
  /// 1.875 · set_down_height / set_down_duration, 0.05 m/s with the defaults).
  Vector3 kickFootDemand(Scalar tau) const noexcept {
    Vector3 position, velocity, acceleration;
    const Scalar curve = trajectory_.duration();
    if (tau < curve || !(config_.set_down_duration + config_.set_down_hold > Scalar(0))) {
      trajectory_.evaluate(tau, position, velocity, acceleration);
      return position;
    }
    const Scalar s = config_.set_down_duration > Scalar(0)
                         ? std::min(Scalar(1), (tau - curve) / config_.set_down_duration)
                         : Scalar(1);
    const Scalar descended = s * s * s * (Scalar(10) + s * (Scalar(-15) + Scalar(6) * s));
    position = geometry_.end;
    position.z() += (Scalar(1) - descended) * config_.set_down_height;
    return position;
  }

  void resetToStance() noexcept {
    for (Eigen::Index c = 0; c < ring_.cols(); ++c) {
      ring_.col(c) = stance_;
    }
    ring_head_ = 0;
    offset_.setZero();
    nominal_ = stance_;
    command_ = stance_;
    preview_.reset(stance_com_.template head<2>());
    lqr_.reset();
    outside_count_ = 0;
    diverged_count_ = 0;
    static_cast<void>(estimator_.reset(stance_));
    abort_status_ = Status::Ok;
    telemetry_ = KickTelemetry<Scalar>();
    estimate_q_ = stance_;
    estimate_qd_.setZero();
    estimate_qdd_.setZero();
  }

  bool acceptable(const SensorInput<Scalar>& input) const noexcept {
    if (input.joint_angles.size() != model_.numCoordinates() || !input.joint_angles.allFinite() ||
        !input.gyro.allFinite()) {
      return false;
    }
    const Scalar margin = config_.sensor_limit_margin;
    if ((input.joint_angles.array() < lower_.array() - margin).any() ||
        (input.joint_angles.array() > upper_.array() + margin).any()) {
      return false;
    }
    return input.gyro.norm() < Scalar(8.7);  // the NAO gyro's range, about 500°/s
  }

  /// Column of the command sent `age` cycles ago (age 0 = the last one sent).
  auto sent(int age) const noexcept {
    const Eigen::Index columns = ring_.cols();
    return ring_.col(((ring_head_ - age) % columns + columns) % columns);
  }
  void pushCommand(const VectorX& q) noexcept {
    ring_head_ = (ring_head_ + 1) % ring_.cols();
    ring_.col(ring_head_) = q;
  }

  /// Kalman (Wenk & Röfer 2014, Sect. 3.1): the estimator on the arriving command, the angles and the gyro (values
  /// it rejects leave their filters predicting; an input of the wrong size is not measured at all). DelayedCommand:
  /// delayed command + filtered offset, rates by backward differences of the delayed commands. Both set the
  /// divergence measures of the balance check.
  void estimate(const SensorInput<Scalar>& input, bool accepted) noexcept {
    const int d = delay_ > 0 ? delay_ - 1 : 0;  // the command sent d+1 cycles before this measurement
    estimator_rejected_ = false;
    rate_deviation_ = Scalar(0);
    if (config_.joint_estimate == JointEstimateKind::Kalman) {
      const bool sized = input.joint_angles.size() == model_.numCoordinates();
      const Status status = sized ? estimator_.update(sent(d), input.joint_angles, input.gyro)
                                  : estimator_.update(sent(d), unmeasured_, unmeasured_.template head<3>());
      telemetry_.estimator_status = status;
      estimator_rejected_ = status != Status::Ok;
      estimate_q_ = estimator_.position();
      estimate_qd_ = estimator_.velocity();
      estimate_qdd_ = estimator_.acceleration();
      deviation_ = (estimate_q_ - estimator_.commandedPosition()).cwiseAbs().maxCoeff();
      rate_deviation_ = (estimate_qd_ - estimator_.commandedVelocity()).cwiseAbs().maxCoeff();
      // How far the estimate is from the sensor values it could use: a sensor drifting off the motion the
      // commands explain is followed only slowly by the filters, so it shows here first.
      if (sized) {
        const Scalar margin = config_.sensor_limit_margin;
        for (Eigen::Index c = 0; c < input.joint_angles.size(); ++c) {
          const Scalar value = input.joint_angles(c);
          if (std::isfinite(value) && value >= lower_(c) - margin && value <= upper_(c) + margin) {
            deviation_ = std::max(deviation_, std::abs(value - estimate_q_(c)));
          }
        }
      }
      if (!(std::isfinite(deviation_) && std::isfinite(rate_deviation_))) {
        deviation_ = std::numeric_limits<Scalar>::infinity();
      }
      telemetry_.estimate_deviation = deviation_;
      return;
    }
    if (accepted) {
      offset_ += config_.offset_filter_gain * (input.joint_angles - sent(d) - offset_);
    }
    estimate_q_ = sent(d) + offset_;
    estimate_qd_ = (sent(d) - sent(d + 1)) / dt_;
    estimate_qdd_ = (sent(d) - Scalar(2) * sent(d + 1) + sent(d + 2)) / (dt_ * dt_);
    deviation_ = accepted ? (input.joint_angles - sent(d)).cwiseAbs().maxCoeff() : Scalar(0);
  }

  Status controlStep(const Vector3& gyro) noexcept {
    const Scalar t = telemetry_.time;
    phase_ = phaseAt(t);
    const Eigen::Index k = std::min<Eigen::Index>(cycle_, plan_length_ - 1);
    telemetry_.demanded_zmp = plan_.col(k);

    ZmpSettings<Scalar> zmp_settings;
    GroundWrench<Scalar> wrench;
    Vector2 zmp;
    if (computeZmp(model_, workspace_, estimate_q_, estimate_qd_, estimate_qdd_, zmp_settings, wrench, zmp) !=
        Status::Ok) {
      return Status::BalanceLost;
    }
    telemetry_.estimated_zmp = zmp;
    telemetry_.support_margin = supportPolygon(phase_).signedDistance(zmp);
    outside_count_ = telemetry_.support_margin < -config_.abort_margin ? outside_count_ + 1 : 0;
    // The estimate has diverged from the robot: far from the commands for abort_cycles cycles.
    const bool diverged = deviation_ > config_.max_joint_deviation || rate_deviation_ > config_.max_rate_deviation;
    diverged_count_ = diverged ? diverged_count_ + 1 : 0;
    if (outside_count_ >= config_.abort_cycles || diverged_count_ >= config_.abort_cycles ||
        gyro.norm() > config_.max_gyro_rate) {
      return Status::BalanceLost;
    }

    // The balancer's COM demand.
    Vector2 com_demand = telemetry_.demanded_zmp;
    if (config_.balancer == BalancerKind::Preview) {
      PreviewStep<Scalar> step;
      const Status status = config_.preview_uses_measured_zmp
                                ? preview_.update(plan_.leftCols(plan_length_), k, zmp, step)
                                : preview_.update(plan_.leftCols(plan_length_), k, step);
      telemetry_.balancer_status = status;
      if (status != Status::Ok) {
        return Status::BalanceLost;
      }
      com_demand = preview_.com();
      telemetry_.model_zmp = step.model_zmp;
    }
    telemetry_.demanded_com = com_demand;

    // The kick foot: on its trajectory and the set-down while kicking, at the start pose otherwise.
    Vector3 position = geometry_.start;
    if (phase_ == KickPhase::Kick) {
      position = kickFootDemand(t - config_.shift_duration);
    }
    telemetry_.demanded_kick_foot = position;

    telemetry_.torso_lean = shiftFraction(t);
    nao::ComIkDemand<Scalar> demand;
    demand.com << com_demand, stance_com_.z();
    demand.sole_R_torso = leanedTorso(telemetry_.torso_lean);
    setKickFoot(position, demand);
    nao::ComIkResult<Scalar> result;
    const Status ik = ik_.solve(model_, workspace_, demand, nominal_, result);
    telemetry_.ik_status = ik;
    // Unreachable with the kick foot still within tolerance (a joint held at its limit) is accepted.
    if (ik == Status::InvalidInput || ik == Status::DimensionMismatch ||
        (ik == Status::Unreachable && !(result.kick_position_error <= config_.max_kick_foot_error))) {
      return Status::Unreachable;
    }
    telemetry_.commanded_com = result.com;  // the COM of the returned iterate, whose poses the workspace holds
    telemetry_.demanded_kick_foot = result.kick_sole_demand;  // the rolled sole's origin when it rolls
    telemetry_.kick_sole_roll = result.kick_sole_roll;
    command_ = nominal_;

    if (config_.balancer == BalancerKind::Lqr) {
      if (computeZmpDerivatives(model_, workspace_, estimate_q_, estimate_qd_, estimate_qdd_, zmp_settings,
                                derivatives_) != Status::Ok) {
        return Status::BalanceLost;
      }
      SupportLegZmpDerivatives<Scalar> leg;
      if (extractSupportLegZmpDerivatives<Scalar>(derivatives_.dzmp_dq, derivatives_.dzmp_dqd,
                                                  derivatives_.dzmp_dqdd, columns_, leg) != Status::Ok) {
        return Status::BalanceLost;
      }
      ZmpLqrBalancerStep<Scalar> step;
      const Status status = lqr_.update(leg, zmp, telemetry_.demanded_zmp, step);
      telemetry_.balancer_status = status;
      if (status != Status::Ok) {
        return Status::BalanceLost;
      }
      command_(columns_.hip_pitch) += step.hip_pitch_offset;
      command_(columns_.ankle_pitch) += step.ankle_pitch_offset;
      command_(columns_.hip_roll) += step.hip_roll_offset;
      command_(columns_.ankle_roll) += step.ankle_roll_offset;
      // The offsets move the torso; the kick leg is re-solved so that the kick foot stays on its trajectory.
      computeForwardKinematics(model_, workspace_, command_);
      PluckerTransform<Scalar> sole;
      sole.translation = position;
      nao::LegAngles<Scalar> angles = nao::LegAngles<Scalar>::Zero();
      const PluckerTransform<Scalar> torso_X_sole = linkPose(model_, workspace_, torso_link_).inverse() * sole;
      Scalar roll = Scalar(0);
      static_cast<void>(profile_.sole_roll ? ik_.kickLeg().solve(torso_X_sole, command_(kick_columns_[0]),
                                                                 config_.sole_roll.relief, angles, roll)
                                           : ik_.kickLeg().solve(torso_X_sole, command_(kick_columns_[0]), angles));
      for (std::size_t j = 1; j < 6; ++j) {
        command_(kick_columns_[j]) = angles(static_cast<Eigen::Index>(j));
      }
    }
    if (!command_.allFinite()) {
      return Status::BalanceLost;
    }
    return Status::Ok;
  }

  void abort(Status reason) noexcept {
    phase_ = KickPhase::Abort;
    abort_status_ = reason;
    abort_from_ = sent(0);  // the last finite command
    abort_cycle_ = cycle_;
    computeForwardKinematics(model_, workspace_, abort_from_);
    // The flat sole's origin under the kick ankle (the sole itself when flat): a rolled sole is brought down rolling
    // back to flat with its ankle on the straight line.
    const PluckerTransform<Scalar> kick_sole = linkPose(model_, workspace_, kick_sole_link_);
    const Scalar foot_height = ik_.kickLeg().footHeight();
    abort_foot_ = kick_sole.translation + foot_height * (kick_sole.rotation.col(2) - Vector3::UnitZ());
    abort_com_ = telemetry_.demanded_com;
    // A lifted kick foot is first put down at its start pose (the COM held over the support foot), so that the
    // joint-space blend to the stance never drives it through the floor.
    foot_down_ = (abort_foot_ - geometry_.start).norm() <= Scalar(0.002);
    nominal_ = abort_from_;
  }
  /// Foot first: the kick foot on a straight line down to its start pose by the COM IK (half the abort time), then
  /// a joint-space blend from there to the stance (both feet down, torso over the feet).
  void abortStep() noexcept {
    const Scalar half = config_.abort_duration / Scalar(2);
    Scalar elapsed = static_cast<Scalar>(cycle_ - abort_cycle_ + 1) * dt_;
    if (!foot_down_) {
      const Scalar s = blend(std::min(Scalar(1), elapsed / half));
      nao::ComIkDemand<Scalar> demand;
      demand.com << abort_com_, stance_com_.z();
      demand.sole_R_torso = leanedTorso(telemetry_.torso_lean);
      setKickFoot(abort_foot_ + s * (geometry_.start - abort_foot_), demand);
      telemetry_.demanded_kick_foot = demand.sole_X_kick_sole.translation;
      nao::ComIkResult<Scalar> result;
      const Status ik = ik_.solve(model_, workspace_, demand, nominal_, result);
      if (ik != Status::InvalidInput && ik != Status::DimensionMismatch && nominal_.allFinite()) {
        command_ = nominal_;
      }
      if (s >= Scalar(1) || ik == Status::InvalidInput || ik == Status::DimensionMismatch) {
        foot_down_ = true;
        abort_from_ = command_;
        abort_cycle_ = cycle_;
      }
      return;
    }
    elapsed = static_cast<Scalar>(cycle_ - abort_cycle_) * dt_;
    const Scalar s = blend(std::min(Scalar(1), elapsed / half));
    command_ = abort_from_ + s * (stance_ - abort_from_);
  }

  KickEngineConfig<Scalar> config_;
  RobotDescription description_;
  Model<Scalar> model_;
  Workspace<Scalar> workspace_;
  KickGeometry<Scalar> geometry_;
  Scalar dt_;
  int delay_;
  nao::ComIk<Scalar> ik_;
  PreviewController<Scalar> preview_;
  ZmpLqrBalancer<Scalar> lqr_;
  ZmpOnlyDerivatives<Scalar> derivatives_;  // the LQR needs only the ZMP rows
  SupportLegJointMotionEstimator<Scalar> estimator_;
  SupportLegJointColumns columns_;
  KickFootTrajectory<Scalar> trajectory_;
  Polygon single_support_;
  Polygon double_support_;
  KickProfile<Scalar> profile_;  // of the last started kick
  KickReachSearch<Scalar> search_;
  Vector3 stance_com_ = Vector3::Zero();
  Eigen::Index kick_sole_link_ = 0;
  Eigen::Index torso_link_ = 0;
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> plan_;
  Eigen::Index plan_length_ = 1;
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> ring_;
  Eigen::Index ring_head_ = 0;
  VectorX stance_, lower_, upper_, offset_, nominal_, command_, abort_from_;
  VectorX estimate_q_, estimate_qd_, estimate_qdd_;
  Scalar deviation_ = Scalar(0);       // max |estimate − delayed command| (DelayedCommand: measured − delayed) [rad]
  Scalar rate_deviation_ = Scalar(0);  // max |estimated − commanded rate| [rad/s] (Kalman)
  bool estimator_rejected_ = false;
  int diverged_count_ = 0;
  VectorX unmeasured_;  // NaN angles for an input of the wrong size
  Scalar ball_clearance_ = std::numeric_limits<Scalar>::infinity();
  VectorX velocity_limit_;    // [rad/s] per coordinate (URDF5; +max when none)
  VectorX max_command_step_;  // command_rate_scale · v_max · Δt [rad]
  std::array<Eigen::Index, 6> kick_columns_{};
  Vector3 abort_foot_ = Vector3::Zero();
  Vector2 abort_com_ = Vector2::Zero();
  bool foot_down_ = true;
  Scalar kick_duration_ = Scalar(0);
  Scalar requested_speed_ = Scalar(0);  // the request's v after the profile's cap
  Scalar planned_speed_ = Scalar(0);    // the v the curve was built for after the re-timing
  KickPhase phase_ = KickPhase::Idle;
  Status abort_status_ = Status::Ok;
  Eigen::Index cycle_ = 0;
  Eigen::Index abort_cycle_ = 0;
  int outside_count_ = 0;
  KickTelemetry<Scalar> telemetry_;
};

template <typename Scalar>
KickEngine<Scalar>::KickEngine(const KickEngineConfig<Scalar>& config)
    : config_(validated(config)),
      description_(nao::description(config.version)),
      model_(description_, config.kick_foot == KickFoot::Right ? "l_sole" : "r_sole"),
      workspace_(model_),
      geometry_(config.geometry.forFoot(config.kick_foot)),
      dt_(static_cast<Scalar>(nao::timing(config.version).motion_cycle)),
      delay_(nao::timing(config.version).command_delay_cycles),
      ik_(description_, model_, ikSettings(config)),
      preview_(previewParameters(config, dt_, Scalar(0.2))),
      lqr_(lqrParameters(config, dt_)),
      derivatives_(model_),
      estimator_(model_, estimatorConfig(config, model_, description_)),
      search_(model_.numCoordinates()) {
  const Eigen::Index n = model_.numCoordinates();
  stance_ = VectorX::Zero(n);
  lower_ = VectorX::Zero(n);
  upper_ = VectorX::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointDescription* joint = description_.findJoint(model_.coordinateName(i));
    lower_(i) = joint != nullptr ? static_cast<Scalar>(joint->lower) : Scalar(-EIGEN_PI);
    upper_(i) = joint != nullptr ? static_cast<Scalar>(joint->upper) : Scalar(EIGEN_PI);
  }
  // Kick stance: both legs bent alike so that the hips are geometry.support_hip.z above the soles, feet flat and
  // parallel, a hip distance apart (the trajectory's start), arms down at the sides, torso upright.
  const Scalar leg_drop = geometry_.support_hip.z() - static_cast<Scalar>(nao::dimensions::foot_height);
  const Scalar bend = std::acos(std::min(Scalar(1), leg_drop / static_cast<Scalar>(nao::dimensions::thigh_length +
                                                                                     nao::dimensions::tibia_length)));
  for (const char* side : {"L", "R"}) {
    const std::string s(side);
    set(stance_, s + "HipPitch", -bend);
    set(stance_, s + "KneePitch", Scalar(2) * bend);
    set(stance_, s + "AnklePitch", -bend);
    set(stance_, s + "ShoulderPitch", Scalar(1.4));
    set(stance_, s + "ShoulderRoll", s == "L" ? Scalar(0.2) : Scalar(-0.2));
  }
  // Joints whose range excludes 0 (the elbow rolls) start at their nearest limit.
  stance_ = stance_.cwiseMax(lower_).cwiseMin(upper_);
  computeForwardKinematics(model_, workspace_, stance_);
  stance_com_ = centerOfMass(model_, workspace_);
  kick_sole_link_ = model_.requireLink(config.kick_foot == KickFoot::Right ? "r_sole" : "l_sole");
  torso_link_ = model_.requireLink("torso");
  preview_ = PreviewController<Scalar>(previewParameters(config, dt_, stance_com_.z()));

  const nao::Side support_side = config.kick_foot == KickFoot::Right ? nao::Side::Left : nao::Side::Right;
  const nao::Side kick_side = support_side == nao::Side::Left ? nao::Side::Right : nao::Side::Left;
  const auto support_outline = nao::soleOutline<Scalar>(support_side);
  const auto kick_outline = nao::soleOutline<Scalar>(kick_side);
  std::array<Vector2, 2 * nao::sole_outline_size> both;
  for (std::size_t i = 0; i < nao::sole_outline_size; ++i) {
    both[i] = support_outline[i];
    both[nao::sole_outline_size + i] = kick_outline[i] + geometry_.start.template head<2>();
  }
  single_support_ = Polygon::convexHull(support_outline);
  double_support_ = Polygon::convexHull(both);

  const std::string prefix = support_side == nao::Side::Left ? "L" : "R";
  // HipYawPitch: one coordinate for both legs (the coupled joint), whichever joint's name it carries.
  const auto yaw_pitch_body = model_.bodyOfJoint(prefix + "HipYawPitch");
  if (!yaw_pitch_body) {
    throw std::invalid_argument("KickEngine: the model has no joint '" + prefix + "HipYawPitch'");
  }
  kick_columns_[0] = model_.body(*yaw_pitch_body).coordinate;
  for (std::size_t j = 1; j < 6; ++j) {
    kick_columns_[j] = require(ik_.kickLeg().jointNames()[j]);
  }
  columns_.hip_pitch = require(prefix + "HipPitch");
  columns_.ankle_pitch = require(prefix + "AnklePitch");
  columns_.hip_roll = require(prefix + "HipRoll");
  columns_.ankle_roll = require(prefix + "AnkleRoll");

  profile_ = kickProfile(config_, Vector2::UnitX().eval());
  const Eigen::Index plan_cycles =
      cyclesOf(config.shift_duration + config.max_kick_duration + config.set_down_duration + config.set_down_hold +
               config.return_duration + config.settle_duration) +
      2;
  plan_.setZero(2, plan_cycles);
  ring_.setZero(n, delay_ + 3);
  offset_ = VectorX::Zero(n);
  nominal_ = stance_;
  command_ = stance_;
  abort_from_ = stance_;
  estimate_q_ = stance_;
  estimate_qd_ = VectorX::Zero(n);
  estimate_qdd_ = VectorX::Zero(n);
  velocity_limit_ = VectorX::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointDescription* joint = description_.findJoint(model_.coordinateName(i));
    const double limit = joint != nullptr ? joint->velocity_limit : std::numeric_limits<double>::infinity();
    velocity_limit_(i) = static_cast<Scalar>(std::min(limit, static_cast<double>(std::numeric_limits<Scalar>::max())));
  }
  max_command_step_ = config_.command_rate_scale * dt_ * velocity_limit_;
  unmeasured_ = VectorX::Constant(n, std::numeric_limits<Scalar>::quiet_NaN());
  resetToStance();
}

template <typename Scalar>
Status KickEngine<Scalar>::start(const KickRequest<Scalar>& request) noexcept {
  if (request.kick_foot != config_.kick_foot || !(request.duration <= config_.max_kick_duration) ||
      !request.ball.allFinite()) {
    return Status::InvalidInput;
  }
  ball_clearance_ = ballClearanceOf(request.ball);
  if (!(ball_clearance_ >= config_.ball_foot_clearance)) {
    return Status::BallOverlapsFoot;
  }
  // The kick's profile: the default, or that of a steep inward kick; restored if the kick is refused.
  const KickProfile<Scalar> previous = profile_;
  profile_ = kickProfile(config_, request.direction);
  profile_.geometry.end.z() += config_.set_down_height;  // the set-down's top (kickFootDemand())
  KickRequest<Scalar> kick = request;
  kick.speed = std::min(kick.speed, profile_.max_speed);
  Status status = search_.plan(reachContext(), kick, trajectory_);
  if (status == Status::Ok && config_.refuse_joint_rate_overrun && !jointRatesWithinLimits()) {
    status = Status::JointRatesExceeded;
  }
  if (status != Status::Ok) {
    profile_ = previous;
    return status;
  }
  requested_speed_ = kick.speed;
  planned_speed_ = trajectory_.requestedSpeed();
  kick_duration_ = trajectory_.duration() + config_.set_down_duration + config_.set_down_hold;
  buildPlan();
  resetToStance();
  phase_ = KickPhase::ShiftZmp;
  cycle_ = 0;
  return Status::Ok;
}

template <typename Scalar>
Status KickEngine<Scalar>::start(KickRequest<Scalar> request, const KickStrength<Scalar>& strength) noexcept {
  Scalar speed = Scalar(0);
  const Status status = footSpeedForStrength(config_.ball, strength, speed);
  if (status != Status::Ok) {
    return status;
  }
  request.speed = speed;
  return start(request);
}

template <typename Scalar>
Status KickEngine<Scalar>::update(const SensorInput<Scalar>& input, JointCommands<Scalar>& commands) noexcept {
  const Eigen::Index n = model_.numCoordinates();
  if (commands.angles.size() != n) {
    return Status::DimensionMismatch;
  }
  const bool accepted = acceptable(input);
  estimate(input, accepted);
  Status status = accepted && !estimator_rejected_ ? Status::Ok : Status::SensorRejected;

  telemetry_.time = static_cast<Scalar>(cycle_) * dt_;
  if (phase_ == KickPhase::Abort) {
    abortStep();
  } else if (phase_ != KickPhase::Idle) {
    const Status control = controlStep(accepted ? input.gyro : Vector3::Zero());
    if (control != Status::Ok) {
      abort(control);
      abortStep();
    }
  }
  if (phase_ == KickPhase::Abort) {
    status = abort_status_;
  }
  telemetry_.phase = phase_;
  command_ = command_.cwiseMax(lower_).cwiseMin(upper_);
  limitCommandRates();
  pushCommand(command_);
  commands.angles = command_;
  ++cycle_;
  return status;
}

// A program that compiles the engine once, in one of its files (`template class kickdyn::KickEngine<double>;`, as
// src/precompiled_engine.cpp does for kickdyn's own programs), defines KICKDYN_EXTERN_ENGINE_DOUBLE (or _FLOAT) for
// all its other files: they then take the constructor, start() and update() from there instead of compiling them
// again, about 3 minutes of g++ -O2 each (docs/integration.md, "Compile time").
#ifdef KICKDYN_EXTERN_ENGINE_DOUBLE
extern template class KickEngine<double>;
#endif
#ifdef KICKDYN_EXTERN_ENGINE_FLOAT
extern template class KickEngine<float>;
#endif

}  // namespace kickdyn
