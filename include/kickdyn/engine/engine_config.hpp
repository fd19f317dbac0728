/// @file engine_config.hpp
/// Configuration, per-cycle input/output and telemetry of the kick engine (kick_engine.hpp).
///
/// Frames and units: everything in the support-foot sole frame (x forward, y left, z up), SI units, angles in rad
/// in the order of the engine's model coordinates (KickEngine::model().coordinateNames()).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/control/preview_controller.hpp"
#include "kickdyn/control/zmp_lqr_balancer.hpp"
#include "kickdyn/engine/kick_strength.hpp"
#include "kickdyn/estimation/joint_motion_estimator.hpp"
#include "kickdyn/kick/kick_geometry.hpp"
#include "kickdyn/kick/kick_request.hpp"
#include "kickdyn/kinematics/nao_leg_ik.hpp"
#include "kickdyn/robots/nao.hpp"
#include "kickdyn/robots/nao_joint_motion_estimation.hpp"
#include "kickdyn/robots/nao_kick_geometry.hpp"

namespace kickdyn {

/// Which balancer keeps the ZMP on its demand.
enum class BalancerKind {
  Lqr,      ///< Wenk & Röfer 2014, Sect. 3.2: LQR on the support-leg joint pairs around a static COM plan
  Preview,  ///< Sect. 3.3: cart-table preview controller, the COM reached by the COM IK
};

/// How the engine estimates the joint motion whose ZMP the balance check and the balancers use (docs/engine.md).
enum class JointEstimateKind {
  Kalman,          ///< Wenk & Röfer 2014, Sect. 3.1: SupportLegJointMotionEstimator (the gyro on the support leg)
  DelayedCommand,  ///< the delayed command, backward differences, a low-pass offset (no gyro)
};

/// Wenk's estimator parameters (nao_joint_motion_estimation.hpp) with the gyro σ of the built-in plant, 0.005 rad/s
/// (NAO_FACTS gives no gyro noise; Wenk's 0.001°/s is 300× below that noise, and the filter then takes the noise
/// for motion of the support leg), and the initial σ of a robot standing at its command (our choice: 0.05°, about
/// the angle sensor's σ; 0.5°/s; 5°/s²): with the generic 1°, 10°/s, 100°/s² the first cycles' large gains put the
/// gyro's noise into the support leg's accelerations.
inline JointMotionEstimatorConfig engineEstimatorParameters() {
  const double deg = nao::detail::kRadPerDegree;
  JointMotionEstimatorConfig parameters = nao::jointMotionEstimatorParameters(nao::Version::V5);
  parameters.gyro_stddev = 0.005;
  parameters.initial_position_stddev = 0.05 * deg;
  parameters.initial_velocity_stddev = 0.5 * deg;
  parameters.initial_acceleration_stddev = 5.0 * deg;
  return parameters;
}

/// The LQR balancer's parameters in the engine: the generic ones with the ZMP error weight Q_e = 1e2 1/m² (see
/// KickEngineConfig::lqr).
template <typename Scalar>
ZmpLqrBalancerParameters<Scalar> engineLqrParameters() {
  ZmpLqrBalancerParameters<Scalar> parameters;
  parameters.error_weight = Scalar(1e2);
  return parameters;
}

/// The engine's phases (docs/engine.md).
enum class KickPhase {
  Idle,       ///< before start(): the stance is held
  ShiftZmp,   ///< the demanded ZMP moves from between the feet into the support sole
  Kick,       ///< the kick foot follows its trajectory, the ZMP is held
  ReturnZmp,  ///< both feet down, the demanded ZMP moves back
  Done,       ///< the kick is over, the stance is held
  Abort,      ///< balance lost or IK failed: moving to the safe stance
};

inline const char* kickPhaseName(KickPhase phase) noexcept {
  switch (phase) {
    case KickPhase::Idle: return "idle";
    case KickPhase::ShiftZmp: return "shift_zmp";
    case KickPhase::Kick: return "kick";
    case KickPhase::ReturnZmp: return "return_zmp";
    case KickPhase::Done: return "done";
    case KickPhase::Abort: return "abort";
  }
  return "unknown";
}

/// What start() changes for a steep inward kick, one whose direction points at least min_inward_angle from x
/// towards the support leg (docs/engine.md, "Steep inward kicks"). With the kick foot flat (Wenk & Röfer 2014,
/// Sect. 2) such a kick's ball segment runs mostly sideways, and beside the support foot it does not fit between the
/// support sole and the kick ankle's roll limit; so the strike moves forward to the support foot's toe: the COM
/// further forward and the torso leaned less (the kick hip 4.2 cm further forward),
/// the ball segment as short as the ball allows, the foot slower (the spline's swing past s1 and s2 shrinks with v).
/// kickdyn's choices, measured for the NAO (not the paper's).
template <typename Scalar>
struct SteepKickProfile {
  bool enabled = true;
  Scalar min_inward_angle = Scalar(0.7);  ///< [rad] (40.1°): 25° kicks keep the default profile, 50° kicks use this
  /// λ1 = the ball radius (the foot meets the ball at r2), λ2 = 0 (r3 = b, the contact point at the ball's centre)
  /// [m]; they replace geometry.lambda1/lambda2.
  Scalar lambda1 = Scalar(0.05);
  Scalar lambda2 = Scalar(0);
  /// Replaces geometry.support_leg_margin [m]: s2 is pulled back to 80 mm beside the support sole origin, in front of
  /// its toe; the foot-collision check (5 mm between the outlines) still holds for the whole curve.
  Scalar support_leg_margin = Scalar(0.08);
  Scalar target_zmp_x = Scalar(0.05);  ///< replaces target_zmp.x() [m] (the sole's front is at 0.0994 m)
  Scalar torso_pitch = Scalar(0.15);   ///< replaces kick_torso_pitch [rad]
  Scalar max_speed = Scalar(0.5);      ///< the request's foot speed v is capped at this [m/s]
};

/// For the steepest inward kicks (80°): where the kick ankle's roll limit binds (the foot far outside the kick hip in
/// the wind-up) the kick sole may roll away from flat about its x axis through the ankle instead of missing its
/// position (nao::AnkleRollRelief: the ankle roll saturates smoothly, the ankle point stays on the trajectory +
/// FootHeight), and the strike circle is wider. A deviation from the paper's flat kick foot (Wenk & Röfer 2014,
/// Sect. 2), kept away from the ball: start() refuses a curve on which the sole rolls near the ball, rolls more than
/// max_roll, dips its lowest outline point below floor_clearance or, projected on the floor, comes closer than
/// geometry.foot_clearance to the support sole while low (docs/engine.md, "80° kicks"). kickdyn's choices, measured.
template <typename Scalar>
struct KickSoleRoll {
  bool enabled = true;
  /// [rad] (64.2°) kicks pointing at least this far inwards; 50° kicks stay flat (measured: with the roll their
  /// wind-up grows and the LQR's true ZMP margin shrinks by 1–6 mm)
  Scalar min_inward_angle = Scalar(1.12);
  /// [m] replaces geometry.strike_radius (0.16 m) for these kicks: that circle around the support hip meets an 80°
  /// kick line beside the support toe only ~26 mm behind b, inside the ball segment (BallOutOfReach); the wider one
  /// leaves s1 to the kick leg's reach disc
  Scalar strike_radius = Scalar(0.2);
  nao::AnkleRollRelief<Scalar> relief;     ///< margin 0.02 rad, saturation width 0.1 rad
  Scalar max_roll = Scalar(0.35);          ///< [rad] largest roll of the sole start() accepts
  Scalar near_ball_roll = Scalar(0.001);   ///< [rad] largest roll within λ1/2 of the ball reference b
  Scalar floor_clearance = Scalar(0.003);  ///< [m] the rolled sole outline's lowest point above the floor
};

template <typename Scalar>
struct KickEngineConfig {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  nao::Version version = nao::Version::V5;  ///< sets the cycle (10 / 12 ms) and the command delay (3 cycles)
  BalancerKind balancer = BalancerKind::Preview;
  KickFoot kick_foot = KickFoot::Right;      ///< the other foot supports; fixed per engine
  /// Right-foot description, mirrored for the left foot (nao::engineKickGeometry(): 85 mm support-leg margin,
  /// λ2 = 0.02 m, the sole outline's front as the contact contour).
  KickGeometry<Scalar> geometry = nao::engineKickGeometry<Scalar>();
  /// Target ZMP in the support sole for a LEFT support foot [m] (Wenk, BH13: (30, −3) mm); mirrored in y.
  Vector2 target_zmp = Vector2(Scalar(0.030), Scalar(-0.003));
  Scalar shift_duration = Scalar(1.0);   ///< ZMP into the sole [s]
  Scalar return_duration = Scalar(1.0);  ///< ZMP back between the feet [s]
  Scalar settle_duration = Scalar(0.5);  ///< hold after the return before Done [s]
  Scalar max_kick_duration = Scalar(3);  ///< longest T accepted by start() (sizes the ZMP plan) [s]
  /// The set-down, kickdyn's extension of the paper's end pose r5 (Wenk & Röfer 2014, Sect. 2: r5 is where the
  /// curve ends, the kick foot's rest pose): the curve ends set_down_height above r5, the foot then descends
  /// vertically onto r5 in set_down_duration (quintic, at rest at both ends) and stays there for set_down_hold, all
  /// within the Kick phase (the ZMP held in the support sole, the torso leaned), before the ZMP moves back. Why: in
  /// MuJoCo the paper's curve puts the sole on the floor 4.5–6 mm early (the robot leans ~2° forward of its
  /// command) while the foot is still drawn back, on its toe corner, and the 50°/80° kicks fall 60–80 ms later
  /// (docs/simulation.md, "The set-down"). All three 0 (usePaperEndPose()): the paper's curve and timing exactly.
  /// [m], [s], [s]
  /// Defaults measured in MuJoCo (docs/simulation.md, "The set-down"): 8 mm, 0.3 s, 0.1 s. The raised r5 reshapes
  /// the whole interpolating curve: with 10 mm start() refuses the 25° kick of test_kick_engine's grid at (0.17,
  /// −0.08), with 15 mm also the 0° kick at T = 1.3 s, ball (0.15, −0.10) (RKneePitch at its limit); with a 0.15 s
  /// descent the robustness set's friction-1.2 kick falls (COP 1.5 mm outside); the hold (0–0.2 s) changed neither.
  Scalar set_down_height = Scalar(0.008);
  Scalar set_down_duration = Scalar(0.3);
  Scalar set_down_hold = Scalar(0.1);
  /// No set-down: the paper's end pose r5 and timing (set_down_height, _duration and _hold all 0).
  void usePaperEndPose() noexcept { set_down_height = set_down_duration = set_down_hold = Scalar(0); }
  /// Forward lean of the torso while the kick foot is up [rad], blended in while the ZMP shifts and out while it
  /// returns: the NAO's hip pitch reaches only 0.484 rad (27.7°) behind an upright torso, too little for the
  /// wind-up behind the support foot; a lean of φ adds φ to that range (kickdyn's choice, docs/engine.md).
  Scalar kick_torso_pitch = Scalar(0.3);
  /// Sideways lean of the torso towards the support foot, blended like the pitch [rad]: the support hip must sit
  /// ~6 cm beside the support sole to bring the COM over it, which upright needs HipRoll at its −0.379 rad limit.
  /// 0.3 rather than 0.2: the kick hip then sits 8 mm further out and 7 mm higher, which widens the strip between the
  /// support foot and the kick ankle's roll limit (0.398 rad) that an inward kick's wind-up must stay in
  /// (docs/engine.md, "Directions"); measured: 8 inward 25° balls start (0.25: 5, 0.35: none).
  Scalar kick_torso_roll = Scalar(0.3);
  int preview_steps = 50;                ///< N of the preview controller (Wenk: 50 frames)
  bool preview_uses_measured_zmp = false;  ///< Sect. 3.3 variant: the estimated ZMP in the error sum
  PreviewParameters<Scalar> preview;     ///< dt, com_height and preview_steps are overwritten from the stance
  /// dt is overwritten from the version. The ZMP error weight is 1e2 rather than the balancer's generic 1e4: in
  /// MuJoCo with the NAO's DC motors the stiffer loop's reaction to the swing put the COP on the support toe
  /// (25° kicks: COP 0.4 mm outside at 1e4, 5.9 mm inside at 1e2; docs/simulation.md, "every other reason").
  ZmpLqrBalancerParameters<Scalar> lqr = engineLqrParameters<Scalar>();
  /// start() checks the trajectory with the kick leg's IK: joints must stay this far inside their limits [rad] ...
  Scalar reach_joint_margin = Scalar(0.02);
  /// ... and the kick knee bent at least this much [rad]: a stretched knee is the leg's singularity, where joint
  /// velocities jump and the ZMP with them ...
  Scalar reach_min_knee_bend = Scalar(0.15);
  int reach_attempts = 8;                ///< ... else the strike circle moves forward, at most this many builds
  Scalar reach_shift = Scalar(0.01);     ///< ... by this much per build [m]
  int ik_iterations = 3;                 ///< bound on the COM-IK steps per cycle (warm-started)
  /// The COM IK holds the kick sole's heading instead of the torso's yaw (ComIkSettings::kick_heading_task).
  bool ik_kick_heading_task = false;
  /// start() re-times the kick-foot trajectory while the joint rates of the kick phase, predicted by the COM IK at
  /// every cycle of the curve, exceed this fraction of the joints' velocity limits (URDF5, the motors' no-load
  /// speeds: 4.16 rad/s for the roll joints and HipYawPitch, 6.40 rad/s for the leg pitch joints): segments away
  /// from the ball are slowed (the kick lasts longer than the request's T), and the contact speed v is lowered only
  /// when the joints at the ball need it (docs/engine.md, "Joint rates in start()"). In (0, 100]; default 0.9: the
  /// commands of the run stay below 0.95 v_max on the test grid (measured, docs/engine.md), under the limiter below.
  Scalar joint_rate_scale = Scalar(0.9);
  int joint_rate_attempts = 8;           ///< ... at most this many rebuilds of the curve
  /// When those rebuilds run out with the predicted rates still above joint_rate_scale · v_max: false (default)
  /// starts the kick anyway (the least fast curve found; KickEngine::jointRatesWithinLimits() says so, the limiter
  /// below holds the commands), true refuses it with Status::JointRatesExceeded (then e.g. retry with a longer T).
  bool refuse_joint_rate_overrun = false;
  /// Safety net in every cycle: no command moves a joint faster than this fraction of its velocity limit (the
  /// abort blend included); telemetry.rate_limited_joints counts the joints held back. In (0, 100]; default 1: the
  /// motors cannot go faster, and the kicks start() re-timed stay below it (none of the test grid is held back).
  Scalar command_rate_scale = Scalar(1);
  JointEstimateKind joint_estimate = JointEstimateKind::Kalman;
  /// The Kalman estimator's parameters (see engineEstimatorParameters()). The engine overwrites cycle_time,
  /// command_delay_cycles (0: it hands over the command arriving at the joints), the joint limits, limit_margin
  /// (= sensor_limit_margin) and support_leg (legs[0] = the left leg for a right kick).
  JointMotionEstimatorConfig estimator = engineEstimatorParameters();
  Scalar offset_filter_gain = Scalar(0.2);  ///< DelayedCommand: low-pass gain on measured − delayed command (0..1]
  Scalar abort_margin = Scalar(0.01);    ///< ZMP this far outside the support polygon counts as lost [m]
  int abort_cycles = 3;                  ///< ... for this many consecutive cycles
  /// The estimate has diverged when, for abort_cycles cycles, a joint's estimate (DelayedCommand: its measurement)
  /// is this far from its delayed command [rad] ...
  Scalar max_joint_deviation = Scalar(0.35);
  Scalar max_rate_deviation = Scalar(4);  ///< ... or its rate this far from the commanded rate [rad/s] (Kalman)
  Scalar max_kick_foot_error = Scalar(0.01);  ///< kick foot this far from its demand (IK clamped): Unreachable [m]
  Scalar max_gyro_rate = Scalar(2.0);    ///< torso angular speed beyond this: falling [rad/s]
  Scalar abort_duration = Scalar(0.5);   ///< time to reach the safe stance after an abort [s]
  Scalar sensor_limit_margin = Scalar(0.2);  ///< joint angles this far beyond their limits are rejected [rad]
  BallModel<Scalar> ball;
  /// start() refuses a ball (BallOverlapsFoot) whose disc (ball.ball_diameter / 2 around its centre) comes closer
  /// than this to the resting kick foot's or the support foot's sole outline (robots/nao_feet.hpp) [m]. 0.5 mm:
  /// the resting NAO sole's front is at x = 0.0994 m, so a 100 mm ball at x = 0.15 m is 0.6 mm in front of it
  /// (MuJoCo: such a ball stays put, one at x ≤ 0.14 m is pushed away before the kick, docs/simulation.md).
  Scalar ball_foot_clearance = Scalar(0.0005);
  SteepKickProfile<Scalar> steep;  ///< steep inward kicks (50°, 80°); see SteepKickProfile
  KickSoleRoll<Scalar> sole_roll;  ///< 80° kicks: the kick sole rolling where the ankle roll binds; see KickSoleRoll
};

/// One cycle's sensor values. Create with KickEngine::makeSensorInput() (sized for the model).
template <typename Scalar>
struct SensorInput {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> joint_angles;  ///< measured angles [rad], model order
  Eigen::Matrix<Scalar, 3, 1> gyro = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< torso angular velocity [rad/s]
};

/// One cycle's joint commands. Create with KickEngine::makeCommands().
template <typename Scalar>
struct JointCommands {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> angles;  ///< target angles [rad], model order
};

/// What the engine did in the last cycle, for logs and plots.
template <typename Scalar>
struct KickTelemetry {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  KickPhase phase = KickPhase::Idle;
  Scalar time = Scalar(0);                    ///< since start() [s]
  Vector2 demanded_zmp = Vector2::Zero();     ///< p_d [m]
  Vector2 estimated_zmp = Vector2::Zero();    ///< ZMP of the estimated joint motion [m]
  Vector2 demanded_com = Vector2::Zero();     ///< the balancer's COM demand [m]
  Vector2 model_zmp = Vector2::Zero();        ///< ZMP of the cart-table model (preview balancer only) [m]
  Vector3 commanded_com = Vector3::Zero();    ///< COM of the commanded angles [m]
  Vector3 demanded_kick_foot = Vector3::Zero();  ///< kick-sole origin demanded [m] (of the rolled sole, KickSoleRoll)
  Scalar kick_sole_roll = Scalar(0);          ///< the kick sole's roll about its x axis demanded by the IK [rad]
  Scalar torso_lean = Scalar(0);              ///< fraction of kick_torso_pitch/_roll demanded from the COM IK
  Scalar support_margin = Scalar(0);          ///< signed distance of the estimated ZMP inside the polygon [m]
  Status ik_status = Status::Ok;
  Status balancer_status = Status::Ok;
  int rate_limited_joints = 0;                ///< joints whose command was held to command_rate_scale · v_max
  Status estimator_status = Status::Ok;       ///< the Kalman estimator's update() (Kalman estimate only)
  Scalar estimate_deviation = Scalar(0);      ///< max |estimated − delayed commanded angle| [rad]
};

}  // namespace kickdyn
