/// @file kick_simulation.hpp
/// One NAO kick in MuJoCo, closed loop: the kick engine reads the simulated joint angles and gyro every motion
/// cycle, its commands reach the position servos after the robot's command delay, and the simulator runs at 1 ms
/// steps in between. Records torso tilt, floor contacts, the centre of pressure (COP) of the contact forces, the
/// engine's estimated ZMP and the ball, and judges falls strictly:
///   * any floor contact of the robot other than the support sole's, and the kick sole's between lift-off and
///     touchdown: while the command that reaches the servos demands it higher than `touch_height`, unless it is the
///     touchdown itself — the kick sole's first floor contact after the ball was hit while its arriving demand
///     descends (`early_touchdown`: a foot set down onto the floor a few millimetres early lands, it does not
///     trip; contacts before the ball or while the demand rises, e.g. a sole dragging at lift-off, stay falls);
///   * a torso tilt over `max_tilt_deg`: the angle between the torso's z axis and where the engine put it (the
///     forward kinematics of the command that reaches the joints now, support sole flat at its start pose) — the
///     engine leans the torso on purpose, so the tilt counts only what the robot did not command;
///   * the COP leaving the support polygon (the support sole's outline; the hull of both soles while the kick sole
///     carries load), or no floor force at all.
/// Frames: the world is the support sole's start frame (x forward, y left, z up; the floor at z = 0); the ball
/// position and kick direction of the request are in it, as in the engine. SI units, angles of the result in
/// degrees where the name says so.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/support_polygon.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/robots/nao_feet.hpp"
#include "kickdyn/robots/nao_kick_geometry.hpp"
#include "kickdyn/sim/mjcf_scene.hpp"
#include "kickdyn/sim/mujoco_plant.hpp"
#include "kickdyn/sim/nao_motors.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace kickdyn::sim {

struct KickSimulationSample;

struct KickSimulationConfig {
  KickEngineConfig<double> engine;       ///< balancer, kick foot, robot version, ...
  KickRequest<double> request;           ///< ball, direction, duration, speed (kick foot = engine.kick_foot)
  SceneOptions scene;                    ///< physics; the ball position is taken from the request
  /// The servos as the NAO's DC motors (nao_motors.hpp: stall torque × scene.gear_efficiency, back-EMF damping),
  /// replacing scene.motors; false: scene.motors as given (empty: URDF5 effort limits, no back-EMF).
  bool nao_motors = true;
  /// The ball's prism of each foot also spans B-Human's 2013 measured front edge (nao::rightFootFrontContour(), the
  /// paper's contact contour, up to 4.8 mm ahead of the 2025 sole outline): the foot as an engine configured with
  /// that contour sees it. false (default): the sole outline alone, the foot of the support polygon, of the
  /// engine's ball check and (nao::rightSoleFrontContour(), the default) of its contact model (with the 2013 contour
  /// a ball at x = 0.15 m overlaps the resting kick foot by ~3.5 mm).
  bool ball_meets_front_contour = false;
  int command_delay_cycles = 3;          ///< [cycles] command → servo target (the robot's, NAO_FACTS: ≈30 ms)
  double settle_time = 0.3;              ///< [s] stance held before start()
  double roll_time = 2.5;                ///< [s] simulated after the engine is done, for the ball to roll out
  double max_tilt_deg = 8.0;
  double touch_height = 0.005;           ///< [m] kick sole may touch the floor while its demand is this low
  /// The kick sole's first contact in the set-down (after the ball was hit, arriving demand descending) is its
  /// touchdown even when the demand is still above touch_height; false: every such contact is a fall.
  bool early_touchdown = true;
  double min_cop_force_fraction = 0.05;  ///< COP judged only with this fraction of the weight on the floor
  /// Called once: in the first cycle in which the ball rolls faster than 0.05 m/s, or at the end of the run if it
  /// never did (KickSimulationResult::ball_hit says which); e.g. to render that frame.
  std::function<void(MujocoPlant&)> on_ball_contact;
  /// Called every motion cycle after the physics steps, with the servo targets that reached the plant in it and the
  /// cycle's sample (e.g. to record joint tracking or servo torques); may be empty.
  std::function<void(const MujocoPlant&, const Eigen::VectorXd&, const KickSimulationSample&)> on_cycle;
};

/// One motion cycle of the record.
struct KickSimulationSample {
  double time = 0;                        ///< [s] since start()
  KickPhase phase = KickPhase::Idle;
  double tilt_deg = 0;
  bool cop_valid = false;
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();            ///< [m] world
  double cop_margin = 0;                                    ///< [m] inside the support polygon (> 0)
  Eigen::Vector2d estimated_zmp = Eigen::Vector2d::Zero();  ///< [m] the engine's
  Eigen::Vector2d demanded_zmp = Eigen::Vector2d::Zero();
  Eigen::Vector3d kick_foot = Eigen::Vector3d::Zero();      ///< [m] simulated kick-sole origin
  Eigen::Vector3d ball = Eigen::Vector3d::Zero();           ///< [m] ball centre
  double floor_force = 0;                                   ///< [N] total normal force on the floor (robot)
  KickTelemetry<double> telemetry;  ///< the engine's telemetry of this cycle (demanded COM, kick foot, margins, ...)
};

struct KickSimulationResult {
  std::string status = "ok";             ///< the engine's status name, or why start() refused
  bool started = false;
  bool fell = false;
  std::string fall_reason;               ///< "", "floor_contact:<geom or body>", "tilt", "cop_outside", "no_contact"
  double fall_time = -1;                 ///< [s] since start(), −1 if it did not fall
  double max_tilt_deg = 0;
  double min_cop_margin_m = std::numeric_limits<double>::infinity();
  double zmp_vs_cop_rms_m = 0;           ///< engine's ZMP vs simulated COP, from start() to done
  double ball_distance_m = 0;
  double ball_direction_deg = 0;         ///< direction of the ball's displacement, from x towards y
  double ball_speed_mps = 0;             ///< the ball's largest speed after the kick
  bool soles_touched = false;            ///< the two sole boxes touched
  bool ball_hit = false;                 ///< the ball rolled faster than 0.05 m/s at some time
  double touchdown_time = -1;            ///< [s] since start(): the kick sole's first floor contact after the ball
  double touchdown_demand_height_m = 0;  ///< [m] the arriving kick-sole demand then (> touch_height: early)
  long cycles = 0;
  std::vector<KickSimulationSample> samples;
};

namespace detail {

inline const char* soleName(KickFoot foot) noexcept { return foot == KickFoot::Right ? "r_sole" : "l_sole"; }

template <std::size_t kCount>
SupportPolygon<double> hullInWorld(const std::array<Eigen::Vector2d, kCount>& points) {
  return SupportPolygon<double>::convexHull(points);
}

inline std::array<Eigen::Vector2d, nao::sole_outline_size> outlineInWorld(nao::Side side,
                                                                          const Eigen::Isometry3d& sole) {
  std::array<Eigen::Vector2d, nao::sole_outline_size> points;
  const auto outline = nao::soleOutline<double>(side);
  for (std::size_t i = 0; i < outline.size(); ++i) {
    points[i] = (sole * Eigen::Vector3d(outline[i].x(), outline[i].y(), 0.0)).head<2>();
  }
  return points;
}

inline double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace detail

/// Runs one kick; throws std::invalid_argument for a bad configuration (engine or scene).
inline KickSimulationResult simulateKick(const KickSimulationConfig& config) {
  constexpr double kDegrees = 57.295779513082320876798;  // 180/π
  KickEngine<double> engine(config.engine);
  const KickFoot kick_foot = config.engine.kick_foot;
  const KickFoot support_foot = kick_foot == KickFoot::Right ? KickFoot::Left : KickFoot::Right;
  const nao::Side support_side = support_foot == KickFoot::Left ? nao::Side::Left : nao::Side::Right;
  const nao::Side kick_side = support_side == nao::Side::Left ? nao::Side::Right : nao::Side::Left;
  const std::string support_sole = detail::soleName(support_foot);
  const std::string kick_sole = detail::soleName(kick_foot);

  SceneOptions scene = config.scene;
  if (config.nao_motors) {
    scene.motors = naoServoMotors();
  }
  scene.soles.clear();
  for (const nao::Side side : {nao::Side::Left, nao::Side::Right}) {
    SoleGeometry sole;
    sole.link = side == nao::Side::Left ? "l_sole" : "r_sole";
    for (const auto& point : nao::soleOutline<double>(side)) {
      sole.outline.push_back(point);
    }
    if (config.ball_meets_front_contour) {
      const CubicBezier<double, 2> contour = nao::rightFootFrontContour<double>();
      const double mirror = side == nao::Side::Left ? -1.0 : 1.0;
      for (int k = 0; k <= 32; ++k) {
        const Eigen::Vector2d point = contour.position(static_cast<double>(k) / 32.0);
        sole.ball_edge.emplace_back(point.x(), mirror * point.y());
      }
    }
    scene.soles.push_back(sole);
  }
  scene.ball_position = Eigen::Vector3d(config.request.ball.x(), config.request.ball.y(), scene.ball_radius);
  MujocoPlant plant(mjcfScene(engine.description(), scene), engine.description(), engine.model().coordinateNames());
  plant.place(engine.stance(), support_sole, Eigen::Vector3d::Zero());
  const double dt = engine.cycleTime();
  const int steps = std::max(1, static_cast<int>(std::lround(dt / plant.timestep())));
  const double weight = engine.description().totalMass() * scene.mass_scale * 9.81;
  if (config.command_delay_cycles < 0 || config.roll_time < 0 || config.settle_time < 0) {
    throw std::invalid_argument("kickdyn::sim::simulateKick: delay, settle and roll times must be >= 0");
  }

  KickSimulationResult result;
  // The commands on their way to the servos, and the kick-foot height each demanded (judged when it arrives).
  std::deque<Eigen::VectorXd> pending(static_cast<std::size_t>(config.command_delay_cycles), engine.stance());
  std::deque<double> pending_foot_height(static_cast<std::size_t>(config.command_delay_cycles), 0.0);
  plant.step(static_cast<int>(std::lround(config.settle_time / plant.timestep())));

  const Status started = engine.start(config.request);
  if (started != Status::Ok) {
    result.status = statusName(started);
    return result;
  }
  result.started = true;
  SensorInput<double> input = engine.makeSensorInput();
  JointCommands<double> commands = engine.makeCommands();
  Workspace<double> workspace(engine.model());
  const Eigen::Index torso = engine.torsoLinkIndex();
  const Eigen::Vector3d ball_start = plant.ballPosition();
  double squared_zmp_cop = 0;
  long zmp_cop_samples = 0;
  double done_time = -1;   // engine done, or an abort's blend to the stance over
  double abort_time = -1;
  bool ball_hit = false;
  bool touched_down = false;
  double previous_foot_height = 0;  // the arriving kick-sole demand of the previous cycle
  Eigen::VectorXd reaching = engine.stance();
  const long max_cycles = static_cast<long>(std::ceil((engine.totalDuration() + 1.0 + config.roll_time) / dt));
  for (long k = 0; k < max_cycles; ++k) {
    input.joint_angles = plant.jointAngles();
    input.gyro = plant.gyro();
    const Status status = engine.update(input, commands);
    pending.push_back(commands.angles);
    pending_foot_height.push_back(engine.telemetry().demanded_kick_foot.z());
    reaching = pending.front();
    const double reaching_foot_height = pending_foot_height.front();
    pending.pop_front();
    pending_foot_height.pop_front();
    plant.setTargets(reaching);
    // Contacts over every physics step of the cycle: the COP is the cycle's mean (force-weighted), any step's
    // contact counts. (A stiff closed chain under a target that steps every cycle makes the contact forces swing
    // by ±20 N within the 10 steps; the last step alone aliased that into the COP, docs/simulation.md.)
    const bool setting_down = config.early_touchdown && ball_hit && reaching_foot_height < previous_foot_height;
    const bool kick_foot_may_touch = touched_down || setting_down || reaching_foot_height <= config.touch_height;
    previous_foot_height = reaching_foot_height;
    double force = 0;  // summed over the steps
    Eigen::Vector2d moment = Eigen::Vector2d::Zero();
    bool kick_sole_loaded = false;
    std::string bad_contact;
    for (int s = 0; s < steps; ++s) {
      plant.step(1);
      for (const FloorContact& contact : plant.floorContacts()) {
        // A contact that carries no force (penetrating but separating) touches nothing, for any rule below.
        if (contact.body == "ball" || !(contact.normal_force > 0.0)) {
          continue;
        }
        force += contact.normal_force;
        moment += contact.normal_force * contact.position.head<2>();
        if (contact.geom == support_sole) {
          continue;
        }
        if (contact.geom == kick_sole) {
          kick_sole_loaded = true;
          if (kick_foot_may_touch) {
            continue;
          }
        }
        if (bad_contact.empty()) {
          bad_contact = contact.geom.empty() ? contact.body : contact.geom;
        }
      }
      result.soles_touched = result.soles_touched || plant.solesTouch("l_sole", "r_sole");
    }
    force /= static_cast<double>(steps);
    moment /= static_cast<double>(steps);
    ++result.cycles;

    const KickTelemetry<double>& tm = engine.telemetry();
    KickSimulationSample sample;
    sample.time = static_cast<double>(k + 1) * dt;
    sample.phase = engine.phase();
    sample.estimated_zmp = tm.estimated_zmp;
    sample.demanded_zmp = tm.demanded_zmp;
    sample.telemetry = tm;
    sample.kick_foot = plant.sitePose(kick_sole).translation();
    if (plant.hasBall()) {
      sample.ball = plant.ballPosition();
      if (!ball_hit && plant.ballVelocity().head<2>().norm() > 0.05) {
        ball_hit = true;
        if (config.on_ball_contact) {
          config.on_ball_contact(plant);
        }
      }
      if (plant.ballPosition().z() < scene.ball_radius + 0.01) {  // rolling, not bouncing off a falling robot
        result.ball_speed_mps = std::max(result.ball_speed_mps, plant.ballVelocity().head<2>().norm());
      }
    }
    // Tilt against the posture the engine commanded (support sole flat at the world origin).
    computeForwardKinematics(engine.model(), workspace, reaching);
    const Eigen::Vector3d commanded_z = linkPose(engine.model(), workspace, torso).rotation.col(2);
    const Eigen::Vector3d actual_z = plant.bodyPose("torso").linear().col(2);
    sample.tilt_deg = detail::angleBetween(commanded_z, actual_z) * kDegrees;

    // The fall criteria (judged until the engine is done and the robot has stood 0.5 s more).
    const bool judging = done_time < 0 || sample.time < done_time + 0.5;
    sample.floor_force = force;
    if (kick_sole_loaded && ball_hit && kick_foot_may_touch && !touched_down) {
      touched_down = true;
      result.touchdown_time = sample.time;
      result.touchdown_demand_height_m = reaching_foot_height;
    }
    if (force > config.min_cop_force_fraction * weight) {
      sample.cop_valid = true;
      sample.cop = moment / force;
      const auto support = detail::outlineInWorld(support_side, plant.sitePose(support_sole));
      if (kick_sole_loaded) {
        const auto kick = detail::outlineInWorld(kick_side, plant.sitePose(kick_sole));
        std::array<Eigen::Vector2d, 2 * nao::sole_outline_size> both;
        std::copy(support.begin(), support.end(), both.begin());
        std::copy(kick.begin(), kick.end(), both.begin() + static_cast<long>(support.size()));
        sample.cop_margin = detail::hullInWorld(both).signedDistance(sample.cop);
      } else {
        sample.cop_margin = detail::hullInWorld(support).signedDistance(sample.cop);
      }
    }
    if (judging) {
      result.max_tilt_deg = std::max(result.max_tilt_deg, sample.tilt_deg);
      if (sample.cop_valid) {
        result.min_cop_margin_m = std::min(result.min_cop_margin_m, sample.cop_margin);
      }
      std::string reason;
      if (!bad_contact.empty()) {
        reason = "floor_contact:" + bad_contact;
      } else if (sample.tilt_deg > config.max_tilt_deg) {
        reason = "tilt";
      } else if (!sample.cop_valid) {
        reason = "no_contact";
      } else if (sample.cop_margin < 0) {
        reason = "cop_outside";
      }
      if (!reason.empty() && !result.fell) {
        result.fell = true;
        result.fall_reason = reason;
        result.fall_time = sample.time;
      }
      if (done_time < 0 && sample.cop_valid) {
        const double difference = (sample.estimated_zmp - sample.cop).norm();
        squared_zmp_cop += difference * difference;
        ++zmp_cop_samples;
      }
    }
    if (config.on_cycle) {
      config.on_cycle(plant, reaching, sample);
    }
    result.samples.push_back(sample);
    if (status != Status::Ok && status != Status::SensorRejected && result.status == "ok") {
      result.status = statusName(status);
    }
    if (abort_time < 0 && engine.phase() == KickPhase::Abort) {
      abort_time = sample.time;
    }
    if (done_time < 0 && (engine.phase() == KickPhase::Done ||
                          (abort_time >= 0 && sample.time > abort_time + engine.config().abort_duration))) {
      done_time = sample.time;
    }
    if (done_time >= 0 && sample.time > done_time + config.roll_time) {
      break;
    }
  }
  result.ball_hit = ball_hit;
  if (!ball_hit && config.on_ball_contact) {
    config.on_ball_contact(plant);
  }
  result.zmp_vs_cop_rms_m = zmp_cop_samples > 0 ? std::sqrt(squared_zmp_cop / static_cast<double>(zmp_cop_samples))
                                                : std::numeric_limits<double>::quiet_NaN();
  if (plant.hasBall()) {
    const Eigen::Vector2d moved = (plant.ballPosition() - ball_start).head<2>();
    result.ball_distance_m = moved.norm();
    result.ball_direction_deg = std::atan2(moved.y(), moved.x()) * kDegrees;
  }
  return result;
}

}  // namespace kickdyn::sim
