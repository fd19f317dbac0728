// The MuJoCo component (label "sim"): the scene written from the NAO description is the engine's rigid-body model
// (MuJoCo's own compiler and kinematics as the second algorithm: masses, COM, sole poses over random postures), the
// robot stands in the kick stance, bad scene options are refused, the ball bounces as its contact softness says
// (MuJoCo's default not at all; its free flight as the conservation check), a closed-loop kick is deterministic
// and its record consistent, left and right kicks mirror each other, a slower straight preview kick stands, and the
// engine's set-down makes 50° and 80° kicks stand that fall with the paper's end pose. The whole matrix of kicks and
// the robustness runs are in test_sim_matrix.cpp (the same program).
#include <catch2/catch.hpp>

#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/robots/nao.hpp"
#include "kickdyn/robots/nao_feet.hpp"
#include "kickdyn/sim/kick_simulation.hpp"
#include "kickdyn/sim/mjcf_scene.hpp"
#include "kickdyn/sim/mujoco_plant.hpp"
#include "kickdyn/sim/nao_motors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

using kickdyn::sim::MujocoPlant;
using kickdyn::sim::SceneOptions;

SceneOptions naoScene() {
  SceneOptions options;
  for (const auto side : {kickdyn::nao::Side::Left, kickdyn::nao::Side::Right}) {
    kickdyn::sim::SoleGeometry sole;
    sole.link = side == kickdyn::nao::Side::Left ? "l_sole" : "r_sole";
    for (const auto& point : kickdyn::nao::soleOutline<double>(side)) {
      sole.outline.push_back(point);
    }
    options.soles.push_back(sole);
  }
  return options;
}

}  // namespace

TEST_CASE("sim scene: MuJoCo's bodies are the engine model's (mass, COM, sole pose)", "[sim]") {
  for (const auto version : {kickdyn::nao::Version::V5, kickdyn::nao::Version::V6}) {
    const kickdyn::RobotDescription robot = kickdyn::nao::description(version);
    SceneOptions options = naoScene();
    options.with_ball = false;
    const kickdyn::Model<double> model(robot, "l_sole");
    kickdyn::Workspace<double> workspace(model);
    MujocoPlant plant(kickdyn::sim::mjcfScene(robot, options), robot, model.coordinateNames());
    CHECK(mj_getTotalmass(plant.model()) == Approx(robot.totalMass()).epsilon(1e-12));

    std::mt19937 rng(7U);
    const Eigen::Index n = model.numCoordinates();
    const Eigen::Index r_sole = model.requireLink("r_sole");
    const int torso = mj_name2id(plant.model(), mjOBJ_BODY, "torso");
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        const kickdyn::JointDescription* joint = robot.findJoint(model.coordinateName(i));
        std::uniform_real_distribution<double> within(joint->lower, joint->upper);
        q(i) = within(rng);
      }
      plant.place(q, "l_sole", Eigen::Vector3d::Zero());  // MuJoCo's world is now the l_sole frame
      kickdyn::computeForwardKinematics(model, workspace, q);
      const Eigen::Vector3d com = kickdyn::centerOfMass(model, workspace);
      const Eigen::Map<const Eigen::Vector3d> mujoco_com(plant.data()->subtree_com + 3 * torso);
      CHECK((mujoco_com - com).norm() < 1e-12);
      const kickdyn::PluckerTransform<double> sole = kickdyn::linkPose(model, workspace, r_sole);
      const Eigen::Isometry3d mujoco_sole = plant.sitePose("r_sole");
      CHECK((mujoco_sole.translation() - sole.translation).norm() < 1e-12);
      CHECK((mujoco_sole.linear() - sole.rotation).norm() < 1e-12);
      CHECK((plant.jointAngles() - q).norm() < 1e-15);
    }
  }
}

TEST_CASE("sim scene: scaled masses and the refusals of bad options", "[sim]") {
  const kickdyn::RobotDescription robot = kickdyn::nao::description(kickdyn::nao::Version::V5);
  SceneOptions options = naoScene();
  options.mass_scale = 1.1;
  const kickdyn::Model<double> model(robot, "l_sole");
  MujocoPlant plant(kickdyn::sim::mjcfScene(robot, options), robot, model.coordinateNames());
  CHECK(mj_getTotalmass(plant.model()) == Approx(1.1 * robot.totalMass() + options.ball_mass).epsilon(1e-12));

  SceneOptions bad = naoScene();
  bad.friction = 0.0;
  CHECK_THROWS_AS(kickdyn::sim::mjcfScene(robot, bad), std::invalid_argument);
  bad = naoScene();
  bad.base_link = "LThigh";  // not the description's root
  CHECK_THROWS_AS(kickdyn::sim::mjcfScene(robot, bad), std::invalid_argument);
  bad = naoScene();
  bad.soles[0].link = "no_such_link";
  CHECK_THROWS_AS(kickdyn::sim::mjcfScene(robot, bad), std::invalid_argument);
  CHECK_THROWS_AS(MujocoPlant("<mujoco><worldbody><bad/></worldbody></mujoco>", robot, model.coordinateNames()),
                  std::invalid_argument);
}

TEST_CASE("sim scene: the NAO stands in the kick stance for two seconds", "[sim]") {
  const kickdyn::KickEngine<double> engine{kickdyn::KickEngineConfig<double>{}};
  const kickdyn::RobotDescription& robot = engine.description();
  SceneOptions options = naoScene();
  options.with_ball = false;
  MujocoPlant plant(kickdyn::sim::mjcfScene(robot, options), robot, engine.model().coordinateNames());
  plant.place(engine.stance(), "l_sole", Eigen::Vector3d::Zero());
  plant.step(2000);
  double force = 0.0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (const auto& contact : plant.floorContacts()) {
    CAPTURE(contact.geom);
    CHECK((contact.geom == "l_sole" || contact.geom == "r_sole"));
    force += contact.normal_force;
    moment += contact.normal_force * contact.position.head<2>();
  }
  // All the weight on the floor, its centre of pressure between the feet (the stance COM's projection).
  CHECK(force == Approx(robot.totalMass() * 9.81).epsilon(0.01));
  const Eigen::Vector2d cop = moment / force;
  CHECK((cop - engine.stanceCom().head<2>()).norm() < 0.01);
  const Eigen::Vector3d torso_z = plant.bodyPose("torso").linear().col(2);
  CHECK(std::acos(std::min(1.0, torso_z.z())) < 0.035);  // 2°
  CHECK(plant.sitePose("l_sole").translation().norm() < 0.002);  // the support sole has not slid
}

TEST_CASE("sim scene: the ball's sole prism can follow the smooth curve through the outline points", "[sim]") {
  // On a regular polygon the centripetal knots are uniform and the Catmull-Rom midpoint of an edge is
  // (-p0 + 9 p1 + 9 p2 - p3) / 16: for points on a circle of radius R, 30° apart, at R (18 cos 15° - 2 cos 45°) / 16
  // = 0.99828 R from the centre, where the chord's midpoint is at R cos 15° = 0.966 R.
  const double radius = 0.05;
  const double step = 3.14159265358979323846 / 6.0;
  std::vector<Eigen::Vector2d> polygon;
  for (int i = 0; i < 12; ++i) {
    polygon.emplace_back(radius * std::cos(step * i), radius * std::sin(step * i));
  }
  const std::vector<Eigen::Vector2d> curve = kickdyn::sim::detail::smoothOutline(polygon, 8);
  REQUIRE(curve.size() == 96);
  for (std::size_t i = 0; i < 12; ++i) {
    CHECK((curve[8 * i] - polygon[i]).norm() < 1e-15);  // through the outline's points
    CHECK(curve[8 * i + 4].norm() ==
          Approx(radius * (18.0 * std::cos(step / 2) - 2.0 * std::cos(1.5 * step)) / 16.0).epsilon(1e-12));
  }
  CHECK(kickdyn::sim::detail::smoothOutline(polygon, 1).size() == 12);  // 1: the polygon itself
  SceneOptions options = naoScene();
  options.ball_hull_subdivisions = 0;
  CHECK_THROWS_AS(kickdyn::sim::mjcfScene(kickdyn::nao::description(kickdyn::nao::Version::V5), options),
                  std::invalid_argument);
}

namespace {

/// The SPL ball dropped from `height` onto the floor beside the standing NAO with the given contact softness:
/// its speed at the first touch, when it leaves the floor again, and the top of its first bounce.
struct BallDrop {
  double impact_speed = 0.0;
  double rebound_speed = 0.0;  // 0: it never left the floor
  double rebound_height = 0.0;
};

BallDrop dropBall(const kickdyn::KickEngine<double>& engine, double height, double timeconst, double dampratio,
                  std::string* mjcf_out = nullptr) {
  const kickdyn::RobotDescription& robot = engine.description();
  SceneOptions options = naoScene();
  options.ball_position = Eigen::Vector3d(1.5, 0.0, options.ball_radius + height);
  options.ball_contact_timeconst = timeconst;
  options.ball_contact_dampratio = dampratio;
  const std::string mjcf = kickdyn::sim::mjcfScene(robot, options);
  if (mjcf_out != nullptr) {
    *mjcf_out = mjcf;
  }
  MujocoPlant plant(mjcf, robot, engine.model().coordinateNames());
  plant.place(engine.stance(), "l_sole", Eigen::Vector3d::Zero());
  const mjModel* m = plant.model();
  const mjData* d = plant.data();
  const int ball = mj_name2id(m, mjOBJ_GEOM, "ball");
  const int joint = mj_name2id(m, mjOBJ_JOINT, "ball");
  const double* z = d->qpos + m->jnt_qposadr[joint] + 2;
  const double* vz = d->qvel + m->jnt_dofadr[joint] + 2;
  BallDrop drop;
  bool touched = false;
  for (int step = 0; step < 1500; ++step) {
    plant.step(1);
    bool touching = false;
    for (int i = 0; i < d->ncon; ++i) {
      touching = touching || d->contact[i].geom1 == ball || d->contact[i].geom2 == ball;
    }
    if (!touched) {
      drop.impact_speed = std::max(drop.impact_speed, -*vz);
      touched = touching;
    } else if (!touching && drop.rebound_speed == 0.0 && *vz > 0.0) {
      drop.rebound_speed = *vz;
    }
    if (touched) {
      drop.rebound_height = std::max(drop.rebound_height, *z - options.ball_radius);
    }
  }
  return drop;
}

}  // namespace

TEST_CASE("sim scene: the ball's contact softness: MuJoCo's default does not bounce, a damping ratio below 1 does",
          "[sim]") {
  const kickdyn::KickEngine<double> engine{kickdyn::KickEngineConfig<double>{}};
  const double height = 0.25;
  const double g = 9.81;
  std::string mjcf;
  const BallDrop soft = dropBall(engine, height, 0.02, 1.0, &mjcf);
  CHECK(mjcf.find("solmix") == std::string::npos);  // the default writes the scene as it was before the option
  CHECK(soft.impact_speed == Approx(std::sqrt(2.0 * g * height)).epsilon(0.01));  // free fall (1 ms Euler steps)
  CHECK(soft.rebound_speed == 0.0);
  CHECK(soft.rebound_height < 0.001);

  // Closed form for a linear spring-damper contact: restitution exp(-ζπ/√(1-ζ²)), 0.37 at ζ = 0.3, 0.16 at 0.5.
  // MuJoCo's impedance and Euler steps make its contact somewhat bouncier (docs/simulation.md: 0.27-0.48).
  const auto linear = [](double zeta) {
    return std::exp(-zeta * 3.14159265358979323846 / std::sqrt(1.0 - zeta * zeta));
  };
  const BallDrop bouncy = dropBall(engine, height, 0.005, 0.3, &mjcf);
  CHECK(mjcf.find("solmix=\"1e9\" solref=\"0.0050000000000000001 0.29999999999999999\"") != std::string::npos);
  const double e_bouncy = bouncy.rebound_speed / bouncy.impact_speed;
  CHECK(e_bouncy > linear(0.3) - 0.05);
  CHECK(e_bouncy < linear(0.3) + 0.15);
  // In flight only gravity acts: the bounce's top is v²/2g above the floor (to the ball's sinking into it).
  CHECK(bouncy.rebound_height == Approx(bouncy.rebound_speed * bouncy.rebound_speed / (2.0 * g)).margin(0.002));
  const BallDrop damped = dropBall(engine, height, 0.005, 0.5);
  const double e_damped = damped.rebound_speed / damped.impact_speed;
  CHECK(e_damped > linear(0.5) - 0.05);
  CHECK(e_damped < linear(0.5) + 0.15);
  CHECK(e_damped < e_bouncy - 0.1);

  SceneOptions bad = naoScene();
  bad.ball_contact_timeconst = 1.5 * bad.timestep;  // MuJoCo needs at least 2 steps
  CHECK_THROWS_AS(kickdyn::sim::mjcfScene(engine.description(), bad), std::invalid_argument);
  bad = naoScene();
  bad.ball_contact_dampratio = 0.0;
  CHECK_THROWS_AS(kickdyn::sim::mjcfScene(engine.description(), bad), std::invalid_argument);
  bad.ball_contact_dampratio = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(kickdyn::sim::mjcfScene(engine.description(), bad), std::invalid_argument);
}

TEST_CASE("sim motors: the NAO's DC-motor servos have the motor data's torque limit, back-EMF and free speed", "[sim]") {
  const kickdyn::KickEngine<double> engine{kickdyn::KickEngineConfig<double>{}};
  const kickdyn::RobotDescription& robot = engine.description();
  const std::vector<kickdyn::sim::ServoMotor> motors = kickdyn::sim::naoServoMotors();
  CHECK(motors.size() == robot.joints.size() - 1 - 2);  // no RHipYawPitch (coupled), no fixed sole joints
  for (const auto& motor : motors) {
    // Independent truth: the URDF5 velocity limits are the motors' no-load speeds over the reductions.
    const kickdyn::JointDescription* joint = robot.findJoint(motor.joint);
    REQUIRE(joint != nullptr);
    CAPTURE(motor.joint);
    CHECK(motor.no_load_speed == Approx(joint->velocity_limit).epsilon(0.01));
  }
  SceneOptions options = naoScene();
  options.with_ball = false;
  options.motors = motors;
  options.gear_efficiency = 0.7;
  options.base_position = Eigen::Vector3d(0.0, 0.0, 5.0);  // in free fall: no contact, no gravity torques
  MujocoPlant plant(kickdyn::sim::mjcfScene(robot, options), robot, engine.model().coordinateNames());
  const mjModel* m = plant.model();
  // The knee: RE-Max 24, 59.5 mN m × 130.85 × 0.7 = 5.45 N m; back-EMF 5.45 N m / (8000 rpm / 130.85).
  const double stall = 0.7 * 0.0595 * 130.85;
  const double no_load = 8000.0 * 3.14159265358979323846 / 30.0 / 130.85;
  const int knee = mj_name2id(m, mjOBJ_JOINT, "RKneePitch");
  const int knee_servo = mj_name2id(m, mjOBJ_ACTUATOR, "RKneePitch");
  CHECK(m->actuator_forcerange[2 * knee_servo + 1] == Approx(stall).epsilon(1e-12));
  CHECK(m->dof_damping[m->jnt_dofadr[knee]] == Approx(options.joint_damping + stall / no_load).epsilon(1e-12));
  const int coupled = mj_name2id(m, mjOBJ_TENDON, "LHipYawPitch_coupled");
  CHECK(m->tendon_damping[coupled] == Approx(0.7 * 0.0595 * 201.3 / (8000.0 * 3.14159265358979323846 / 30.0 / 201.3))
                                          .epsilon(1e-12));
  // A step of the knee's target across its range: the joint accelerates to, never past, the no-load speed
  // (its rate relative to the thigh; the motor's torque is zero there).
  Eigen::VectorXd q = engine.stance();
  const Eigen::Index i = *engine.model().coordinateIndex("RKneePitch");
  q(i) = 2.0;
  plant.place(q, "l_sole", options.base_position);
  q(i) = 0.0;
  plant.setTargets(q);
  double fastest = 0.0;
  for (int step = 0; step < 300; ++step) {
    plant.step(1);
    fastest = std::max(fastest, std::abs(plant.data()->qvel[m->jnt_dofadr[knee]]));
  }
  CHECK(fastest < no_load);
  CHECK(fastest > 0.8 * no_load);
}

TEST_CASE("sim kick: a closed-loop kick is deterministic and its record consistent", "[sim]") {
  kickdyn::sim::KickSimulationConfig config;
  config.request.kick_foot = config.engine.kick_foot;
  config.request.ball = Eigen::Vector2d(0.15, -0.09);
  config.roll_time = 1.0;
  const kickdyn::sim::KickSimulationResult first = kickdyn::sim::simulateKick(config);
  const kickdyn::sim::KickSimulationResult second = kickdyn::sim::simulateKick(config);
  REQUIRE(first.started);
  REQUIRE(first.samples.size() == second.samples.size());
  CHECK(first.ball_distance_m == second.ball_distance_m);
  CHECK(first.max_tilt_deg == second.max_tilt_deg);
  CHECK(first.fell == second.fell);
  // The record agrees with the summary: the largest tilt, the smallest COP margin, the ball's displacement.
  bool any_cop = false;
  for (const auto& sample : first.samples) {
    if (!first.fell || sample.time <= first.fall_time) {
      CHECK(sample.tilt_deg <= first.max_tilt_deg);
    }
    any_cop = any_cop || sample.cop_valid;
  }
  CHECK(any_cop);
  CHECK(std::isfinite(first.zmp_vs_cop_rms_m));
  // Quasi-static: while the weight shifts onto the support foot (1 s, both soles on the floor), the engine's ZMP
  // from its inverse dynamics and the COP of MuJoCo's contact forces (the cycle's mean) agree to a centimetre.
  double squared = 0.0;
  int shift_samples = 0;
  for (const auto& sample : first.samples) {
    if (sample.phase == kickdyn::KickPhase::ShiftZmp && sample.cop_valid) {
      squared += (sample.estimated_zmp - sample.cop).squaredNorm();
      ++shift_samples;
    }
  }
  REQUIRE(shift_samples > 50);
  // [m] measured 8.4 mm; the COP of the last physics step alone (recorded so before 2026-12-15): 32 mm, biased
  // 27 mm towards the support foot, the phase of the in-cycle force swing at which it was sampled.
  CHECK(std::sqrt(squared / shift_samples) < 0.012);
  const Eigen::Vector2d moved = first.samples.back().ball.head<2>() - config.request.ball;
  CHECK(moved.norm() == Approx(first.ball_distance_m).margin(1e-6));
  if (first.fell) {
    CHECK_FALSE(first.fall_reason.empty());
    CHECK(first.fall_time > 0.0);
  }
}

TEST_CASE("sim kick: a left kick is the mirror image of the right kick", "[sim]") {
  // The robot, the stance, the engine's commands and the scene are mirror-symmetric (y -> -y), so the physics must
  // be too: the left kick's record is the right kick's with y negated. The coupled HipYawPitch was once driven on
  // the left joint alone, the right one following through a soft equality constraint: 5-8 mrad apart under load,
  // and the right kick fell at lift-off while the left one tipped in the swing.
  // The LQR kick: with the preview controller the double-support COP (statically indeterminate between the feet)
  // drifts apart by a few mm at the solver's round-off and the kick sole's slip at lift-off amplifies it.
  kickdyn::sim::KickSimulationConfig right;
  right.engine.balancer = kickdyn::BalancerKind::Lqr;
  right.request.kick_foot = right.engine.kick_foot = kickdyn::KickFoot::Right;
  right.request.ball = Eigen::Vector2d(0.15, -0.09);
  right.roll_time = 0.3;
  kickdyn::sim::KickSimulationConfig left = right;
  left.request.kick_foot = left.engine.kick_foot = kickdyn::KickFoot::Left;
  left.request.ball = Eigen::Vector2d(0.15, 0.09);
  double coupling_gap = 0.0;  // |LHipYawPitch - RHipYawPitch| in the simulated robot
  right.on_cycle = [&coupling_gap](const MujocoPlant& plant, const Eigen::VectorXd&,
                                   const kickdyn::sim::KickSimulationSample&) {
    const mjModel* m = plant.model();
    const double l = plant.data()->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "LHipYawPitch")]];
    const double r = plant.data()->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "RHipYawPitch")]];
    coupling_gap = std::max(coupling_gap, std::abs(l - r));
  };
  const kickdyn::sim::KickSimulationResult a = kickdyn::sim::simulateKick(right);
  const kickdyn::sim::KickSimulationResult b = kickdyn::sim::simulateKick(left);
  REQUIRE(a.started);
  REQUIRE(b.started);
  CHECK(coupling_gap < 1e-3);  // [rad] (measured 0.14 mrad; the soft constraint let them 5-8 mrad apart)
  const std::size_t n = std::min(a.samples.size(), b.samples.size());
  const double horizon = a.fell ? a.fall_time : a.samples.back().time;
  double worst_cop = 0.0;
  double worst_cop_time = 0.0;
  double worst_tilt = 0.0;
  double worst_foot = 0.0;
  for (std::size_t i = 0; i < n && a.samples[i].time <= horizon; ++i) {
    const auto& s = a.samples[i];
    const auto& t = b.samples[i];
    if (s.cop_valid && t.cop_valid && (s.cop - Eigen::Vector2d(t.cop.x(), -t.cop.y())).norm() > worst_cop) {
      worst_cop = (s.cop - Eigen::Vector2d(t.cop.x(), -t.cop.y())).norm();
      worst_cop_time = s.time;
    }
    worst_tilt = std::max(worst_tilt, std::abs(s.tilt_deg - t.tilt_deg));
    worst_foot = std::max(worst_foot, (s.kick_foot - Eigen::Vector3d(t.kick_foot.x(), -t.kick_foot.y(),
                                                                      t.kick_foot.z())).norm());
  }
  CAPTURE(worst_cop_time, a.fall_time, a.fall_reason);
  // [m] measured 6.3 mm at 0.64 s with the DC motors (0 with the effort-limited servos): a momentary flicker of
  // the unloading kick sole's contacts, 0.0 mm before 0.59 s and again from 0.89 s; before the fix the right kick
  // fell 0.3 s earlier.
  CHECK(worst_cop < 0.01);
  CHECK(worst_tilt < 0.2);    // [deg] (measured 0.011)
  CHECK(worst_foot < 0.001);  // [m] (measured 0.035 mm)
  CHECK(a.fell == b.fell);
}

TEST_CASE("sim kick: a slower straight preview kick stands; the kick sole lands early, after the ball", "[sim]") {
  // T = 1.2 s instead of the paper's 0.9 s (docs/simulation.md: at 0.9 s the swing's ZMP exceeds what the support
  // ankle's torque limit holds). Both feet land: the kick sole first touches the floor in the set-down while its
  // arriving demand is still a few mm up (the robot leans ~2.5° forward). That is the touchdown, not a fall;
  // judged the other way (early_touchdown = false), the same run's only fault is that contact.
  // Servos limited to the URDF5 efforts without back-EMF (nao_motors = false): with the NAO's DC motors the kick
  // leg could not reach the 8-9.5 rad/s the engine commanded before c3b315a (no-load speed 6.4 rad/s); the re-timed
  // engine's kick stands with them too (docs/simulation.md, 04:55 UTC). Pinned to the paper's timing (no re-timing
  // for the motors' speeds, as before c3b315a): re-timed, the kick sole lands with its demand 4.98 mm up, at the
  // touch height, so the early landing this case is about no longer happens. And to the paper's end pose (no
  // set-down): the engine's set-down lands the foot in its slow vertical descent, where every landing is early.
  kickdyn::sim::KickSimulationConfig config;
  config.nao_motors = false;
  config.engine.joint_rate_scale = 100.0;
  config.engine.command_rate_scale = 100.0;
  config.engine.usePaperEndPose();
  config.engine.balancer = kickdyn::BalancerKind::Preview;
  config.request.kick_foot = config.engine.kick_foot = kickdyn::KickFoot::Right;
  config.request.ball = Eigen::Vector2d(0.15, -0.09);
  config.request.duration = 1.2;
  config.roll_time = 1.0;
  const kickdyn::sim::KickSimulationResult result = kickdyn::sim::simulateKick(config);
  REQUIRE(result.started);
  CAPTURE(result.fall_reason, result.fall_time);
  CHECK(result.status == "ok");
  CHECK_FALSE(result.fell);
  CHECK(result.max_tilt_deg < config.max_tilt_deg);
  CHECK(result.min_cop_margin_m > 0.0);
  CHECK(result.ball_distance_m >= 0.3);
  CHECK(std::abs(result.ball_direction_deg) < 10.0);
  // The touchdown: after the ball left its place, with the demand still above touch_height (an early landing).
  double ball_moved_time = -1.0;
  for (const auto& sample : result.samples) {
    if ((sample.ball.head<2>() - config.request.ball).norm() > 0.005) {
      ball_moved_time = sample.time;
      break;
    }
  }
  REQUIRE(ball_moved_time > 0.0);
  CHECK(result.touchdown_time > ball_moved_time);
  CHECK(result.touchdown_demand_height_m > config.touch_height);
  CHECK(result.touchdown_demand_height_m < 0.02);  // [m] the strike plane's height: a landing, not a swing scrape

  kickdyn::sim::KickSimulationConfig strict = config;
  strict.early_touchdown = false;
  const kickdyn::sim::KickSimulationResult judged_strictly = kickdyn::sim::simulateKick(strict);
  CHECK(judged_strictly.fell);
  CHECK(judged_strictly.fall_reason == "floor_contact:r_sole");
  CHECK(judged_strictly.fall_time == Approx(result.touchdown_time).margin(1e-9));
  CHECK(judged_strictly.ball_distance_m == Approx(result.ball_distance_m).margin(1e-12));  // the physics is the same
}

TEST_CASE("sim kick: at the paper's timing a 25° LQR kick stands with the ZMP-error weight 100, not with 1e4", "[sim]") {
  // docs/simulation.md (2026-12-15, LQR): the LQR's reaction to the swing's ZMP excursion moves the COP onto the
  // support toe (0.4 mm outside at 1.45 s, estimated ZMP 77 mm) where the unbalanced preview-like motion keeps
  // 12 mm inside; a weaker error weight lets the kick stand. Not the command delay: 0-4 cycles give the same.
  // At the paper's timing (no re-timing for the motors' speeds, the engine's defaults before c3b315a; no set-down,
  // the paper's end pose): re-timed, this kick stands at either weight (COP 5.3 mm inside at 1e4). 100 is the
  // engine's default weight (engineLqrParameters()), the timing here is not its default.
  kickdyn::sim::KickSimulationConfig config;
  config.engine.joint_rate_scale = 100.0;
  config.engine.command_rate_scale = 100.0;
  config.engine.usePaperEndPose();
  config.engine.balancer = kickdyn::BalancerKind::Lqr;
  config.request.kick_foot = config.engine.kick_foot = kickdyn::KickFoot::Right;
  config.request.ball = Eigen::Vector2d(0.15, -0.08);
  config.request.direction = kickdyn::KickRequest<double>::directionFromDegrees(25.0);
  config.roll_time = 1.0;
  config.engine.lqr.error_weight = 1e4;  // the balancer's generic default, the engine's until 2026-12-15
  const kickdyn::sim::KickSimulationResult strong = kickdyn::sim::simulateKick(config);
  config.engine.lqr.error_weight = 100.0;
  const kickdyn::sim::KickSimulationResult weak = kickdyn::sim::simulateKick(config);
  REQUIRE(strong.started);
  REQUIRE(weak.started);
  CAPTURE(strong.fall_reason, strong.fall_time, weak.fall_reason, weak.fall_time);
  CHECK(strong.fell);
  CHECK(strong.fall_reason == "cop_outside");
  CHECK_FALSE(weak.fell);
  CHECK(weak.min_cop_margin_m > 0.003);  // [m] measured 5.9 mm
  CHECK(weak.ball_distance_m >= 0.3);
  CHECK(std::abs(weak.ball_direction_deg - 25.0) < 10.0);  // [deg] measured 19.2°
}

TEST_CASE("sim kick: the set-down lets the 50° and 80° kicks stand that fall with the paper's end pose", "[sim]") {
  // docs/simulation.md (2026-12-15, "the set-down"): with the paper's curve the kick sole lands 4.5–6 mm early while
  // still drawn back, on its toe corner, and the support foot rocks onto its toe (COP outside at the end of the Kick
  // phase); set down from 8 mm above its rest pose, the same kicks stand (COP 7.1–8.0 mm / 13.9–14.6 mm inside;
  // the engine's sole-outline contour, 2026-12-15).
  using Kick = std::pair<double, std::array<double, 2>>;  // direction [deg], ball [m]
  for (const auto balancer : {kickdyn::BalancerKind::Preview, kickdyn::BalancerKind::Lqr}) {
    for (const auto& [degrees, ball] : {Kick{50.0, {0.21, -0.06}}, Kick{80.0, {0.165, -0.0575}}}) {
      kickdyn::sim::KickSimulationConfig config;  // the engine's defaults: the set-down on
      config.engine.balancer = balancer;
      config.request.kick_foot = config.engine.kick_foot = kickdyn::KickFoot::Right;
      config.request.ball = Eigen::Vector2d(ball[0], ball[1]);
      config.request.direction = kickdyn::KickRequest<double>::directionFromDegrees(degrees);
      config.roll_time = 1.0;
      REQUIRE(config.engine.set_down_height > 0.0);
      const kickdyn::sim::KickSimulationResult set_down = kickdyn::sim::simulateKick(config);
      kickdyn::sim::KickSimulationConfig paper = config;
      paper.engine.usePaperEndPose();
      const kickdyn::sim::KickSimulationResult without = kickdyn::sim::simulateKick(paper);
      CAPTURE(balancer == kickdyn::BalancerKind::Lqr ? "lqr" : "preview", degrees, set_down.fall_reason,
              set_down.fall_time, without.fall_reason, without.fall_time);
      REQUIRE(set_down.started);
      REQUIRE(without.started);
      CHECK_FALSE(set_down.fell);
      CHECK(set_down.min_cop_margin_m > 0.003);  // [m] measured 7.1–8.0 mm (50°), 13.9–14.6 mm (80°)
      CHECK(set_down.ball_distance_m >= 0.3);
      // The touchdown comes in the descent, after the ball, with the sole flat and nearly down.
      CHECK(set_down.touchdown_time > 0.0);
      CHECK(set_down.touchdown_demand_height_m < config.engine.set_down_height);
      CHECK(without.fell);
      CHECK(without.fall_reason == "cop_outside");
    }
  }
}
