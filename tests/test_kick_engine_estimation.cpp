// The kick engine's joint-motion estimate and joint rates on the built-in plant: the Kalman estimator of Sect. 3.1
// against the delayed command (both against the plant's true motion), rejected and diverging sensors, the foot
// re-timed by start() for the joints' velocity limits and the per-cycle rate limit as a safety net.
#include <catch2/catch.hpp>

#include "kickdyn/engine/kick_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

using kickdyn::BalancerKind;
using kickdyn::JointEstimateKind;
using kickdyn::KickEngine;
using kickdyn::KickEngineConfig;
using kickdyn::KickFoot;
using kickdyn::KickRequest;
using kickdyn::Status;

namespace {

KickEngineConfig<double> configWith(BalancerKind balancer, KickFoot foot, JointEstimateKind estimate) {
  KickEngineConfig<double> config;
  config.balancer = balancer;
  config.kick_foot = foot;
  config.joint_estimate = estimate;
  return config;
}

/// nao_kick's default kick: ball (0.15, −0.09) m (mirrored for the left foot), 0°, T = 0.9 s, v = 1 m/s.
KickRequest<double> defaultRequest(KickFoot foot) {
  KickRequest<double> request;
  request.kick_foot = foot;
  request.ball = Eigen::Vector2d(0.15, foot == KickFoot::Left ? 0.09 : -0.09);
  request.direction = Eigen::Vector2d::UnitX();
  request.duration = 0.9;
  request.speed = 1.0;
  return request;
}

/// The largest |command step| / (Δt · v_max) of a run over all joints, measured from the commands themselves.
struct RateRun {
  kickdyn::KickRunSummary<double> summary;
  double peak_rate_ratio = 0;
  bool finite = true;
  bool within_limits = true;
  double lifted_time = 0;  ///< last − first time the plant's kick foot is more than 1 mm from its resting pose [s]
};

RateRun runMeasuringRates(KickEngine<double>& engine, unsigned seed) {
  RateRun run;
  kickdyn::KickRunLog<double> log;
  run.summary = kickdyn::runKick(engine, seed, &log);
  const auto& model = engine.model();
  const auto first_command = log.header.empty() ? std::size_t(0) : std::size_t(22);  // after the 22 named columns
  Eigen::VectorXd previous = engine.stance();
  const auto truePlantFoot = [](const std::vector<double>& row) { return Eigen::Vector3d(row[16], row[17], row[18]); };
  const Eigen::Vector3d resting = log.rows.empty() ? Eigen::Vector3d::Zero() : truePlantFoot(log.rows.front());
  double first_lifted = -1;
  for (const auto& row : log.rows) {
    if ((truePlantFoot(row) - resting).norm() > 0.001) {
      first_lifted = first_lifted < 0 ? row[0] : first_lifted;
      run.lifted_time = row[0] - first_lifted;
    }
    Eigen::VectorXd command(model.numCoordinates());
    for (Eigen::Index i = 0; i < command.size(); ++i) command(i) = row[first_command + static_cast<std::size_t>(i)];
    run.finite = run.finite && command.allFinite();
    for (Eigen::Index i = 0; i < command.size(); ++i) {
      const auto* joint = engine.description().findJoint(model.coordinateName(i));
      run.within_limits = run.within_limits && command(i) >= joint->lower - 1e-12 && command(i) <= joint->upper + 1e-12;
      const double ratio = std::abs(command(i) - previous(i)) / (engine.cycleTime() * joint->velocity_limit);
      run.peak_rate_ratio = std::max(run.peak_rate_ratio, ratio);
    }
    previous = command;
  }
  return run;
}

}  // namespace

TEST_CASE("start() re-times the kick so that the commanded joint rates stay within the motors' speeds",
          "[engine][rates]") {
  for (const BalancerKind balancer : {BalancerKind::Preview, BalancerKind::Lqr}) {
    CAPTURE(balancer == BalancerKind::Lqr ? "lqr" : "preview");
    // The paper's timing (no re-timing, no limiter): the default 1 m/s kick is faster than the URDF5 limits allow,
    // at the kick ankle while the foot passes the ball (measured 1.48 v_max).
    KickEngineConfig<double> paper_timing = configWith(balancer, KickFoot::Right, JointEstimateKind::Kalman);
    paper_timing.joint_rate_scale = 1;
    paper_timing.joint_rate_attempts = 0;
    paper_timing.command_rate_scale = 100;
    KickEngine<double> uncapped(paper_timing);
    REQUIRE(uncapped.start(defaultRequest(KickFoot::Right)) == Status::Ok);
    CHECK_FALSE(uncapped.speedCappedByJointRates());
    // Not re-timed: start() says the rates are over (and kicks: refuse_joint_rate_overrun is off by default) ...
    CHECK_FALSE(uncapped.jointRatesWithinLimits());
    CHECK(uncapped.requestedSpeed() == 1.0);
    CHECK(uncapped.plannedSpeed() == 1.0);
    // ... or refuses the kick when asked to, the engine staying idle.
    KickEngineConfig<double> refusing_config = paper_timing;
    refusing_config.refuse_joint_rate_overrun = true;
    KickEngine<double> refusing(refusing_config);
    CHECK(refusing.start(defaultRequest(KickFoot::Right)) == Status::JointRatesExceeded);
    CHECK(refusing.phase() == kickdyn::KickPhase::Idle);
    CHECK(refusing.jointRateRatio() == Approx(uncapped.jointRateRatio()).epsilon(1e-12));
    CHECK(uncapped.trajectory().duration() == Approx(0.9).margin(1e-12));  // kickDuration() adds the set-down
    CHECK(uncapped.jointRatePeakSegment() == 2);  // the ball segment
    const RateRun fast = runMeasuringRates(uncapped, 3U);
    CHECK(fast.summary.rate_limited_cycles == 0);
    CHECK(fast.peak_rate_ratio > 1.3);
    // The prediction (COM fixed on the target ZMP) against the run's commands (the balancer's COM, the LQR's
    // offsets), independently differenced here.
    CHECK(uncapped.jointRateRatio() == Approx(fast.peak_rate_ratio).epsilon(0.1));
    CHECK(fast.summary.max_command_rate_ratio == Approx(fast.peak_rate_ratio).epsilon(1e-9));

    // The defaults: re-timed to joint_rate_scale (0.9) of v_max, the limiter at 1 v_max.
    const KickEngineConfig<double> defaults = configWith(balancer, KickFoot::Right, JointEstimateKind::Kalman);
    KickEngine<double> engine(defaults);
    REQUIRE(engine.start(defaultRequest(KickFoot::Right)) == Status::Ok);
    CHECK(engine.unretimedJointRateRatio() * defaults.joint_rate_scale ==
          Approx(uncapped.jointRateRatio()).epsilon(1e-9));
    CHECK(engine.jointRateRatio() <= 1.0);
    CHECK(engine.jointRatesWithinLimits());
    // At the ball only v acts: the contact speed is lowered (reported), the other segments are slowed. The request's
    // v stays requestedSpeed(); plannedSpeed() is the lowered one.
    CHECK(engine.speedCappedByJointRates());
    CHECK(engine.requestedSpeed() == 1.0);
    CHECK(engine.plannedSpeed() < 0.7);
    CHECK(engine.plannedSpeed() > 0.5);
    CHECK(engine.trajectory().contactSpeed() == Approx(engine.plannedSpeed()).epsilon(1e-4));
    CHECK(engine.kickDuration() > 0.95);
    CHECK(engine.trajectory().requestedDuration() == Approx(0.9).margin(1e-12));
    // The same engine refusing overruns starts this kick: its re-timing succeeded.
    KickEngineConfig<double> strict = defaults;
    strict.refuse_joint_rate_overrun = true;
    KickEngine<double> strict_engine(strict);
    CHECK(strict_engine.start(defaultRequest(KickFoot::Right)) == Status::Ok);
    CHECK(engine.trajectory().segmentStretch()(2) == 1.0);
    WARN("default kick, " << (balancer == BalancerKind::Lqr ? "LQR" : "preview") << ": paper's timing "
                          << uncapped.jointRateRatio() << " v_max predicted at " << uncapped.jointRatePeakCoordinate()
                          << ", " << fast.peak_rate_ratio << " v_max in the run; re-timed "
                          << engine.jointRateRatio() * defaults.joint_rate_scale << " v_max predicted at "
                          << engine.jointRatePeakCoordinate() << " (segment " << engine.jointRatePeakSegment()
                          << "), T " << engine.kickDuration() << " s, contact speed "
                          << engine.trajectory().contactSpeed() << " m/s");
    const RateRun run = runMeasuringRates(engine, 3U);
    CHECK(run.summary.status == Status::Ok);
    CHECK(run.summary.rate_limited_cycles == 0);
    CHECK(run.peak_rate_ratio <= defaults.joint_rate_scale + 0.07);
    // The plant's true kick foot: it passes the ball at the planned (lowered) speed, not the requested one (its
    // backward difference over one cycle against the curve's speed: within kSpeedTolerance of the sampled demand and
    // the demand within 10 % of the curve, tests/test_kick_engine.cpp) ...
    CHECK(run.summary.contact);
    CHECK(run.summary.ball_contact_speed == Approx(engine.plannedSpeed()).epsilon(0.1));
    // ... and is off its rest pose for the re-timed curve's duration, not the request's T: from its first to its
    // last cycle more than 1 mm away (the curve starts at rest, so a little less than the curve; within the Kick
    // phase, which may add a set-down held at rest).
    CHECK(run.lifted_time <= engine.kickDuration() + 1e-9);
    CHECK(run.lifted_time >= engine.trajectory().duration() - 0.08);
    CHECK(run.lifted_time > 0.9 + 0.02);
    WARN("true foot: " << run.summary.ball_contact_speed << " m/s at the ball (planned " << engine.plannedSpeed()
                       << "), lifted " << run.lifted_time << " s of the kick's " << engine.kickDuration() << " s");
  }
}

TEST_CASE("the per-cycle rate limit holds commands to the velocity limits when it engages", "[engine][rates]") {
  // Crafted: the limiter at 20 % of v_max, below what start() planned for (joint_rate_scale 0.9).
  KickEngineConfig<double> config = configWith(BalancerKind::Preview, KickFoot::Right, JointEstimateKind::Kalman);
  config.command_rate_scale = 0.2;
  KickEngine<double> engine(config);
  REQUIRE(engine.start(defaultRequest(KickFoot::Right)) == Status::Ok);
  const RateRun run = runMeasuringRates(engine, 5U);
  CHECK(run.summary.rate_limited_cycles > 0);
  CHECK(run.finite);
  CHECK(run.within_limits);
  CHECK(run.peak_rate_ratio <= 0.2 * (1 + 1e-9));
}

TEST_CASE("the Kalman estimate tracks the plant's true joint motion better than the delayed command",
          "[engine][estimation]") {
  for (const BalancerKind balancer : {BalancerKind::Preview, BalancerKind::Lqr}) {
    CAPTURE(balancer == BalancerKind::Lqr ? "lqr" : "preview");
    KickEngine<double> kalman(configWith(balancer, KickFoot::Right, JointEstimateKind::Kalman));
    KickEngine<double> delayed(configWith(balancer, KickFoot::Right, JointEstimateKind::DelayedCommand));
    REQUIRE(kalman.start(defaultRequest(KickFoot::Right)) == Status::Ok);
    REQUIRE(delayed.start(defaultRequest(KickFoot::Right)) == Status::Ok);
    const auto k = kickdyn::runKick(kalman, 11U);
    const auto d = kickdyn::runKick(delayed, 11U);
    WARN("angle error RMS/max: Kalman " << k.rms_angle_estimate_error << " / " << k.max_angle_estimate_error
                                        << " rad, delayed command " << d.rms_angle_estimate_error << " / "
                                        << d.max_angle_estimate_error << " rad; rate error RMS/max: Kalman "
                                        << k.rms_rate_estimate_error << " / " << k.max_rate_estimate_error
                                        << " rad/s, delayed command " << d.rms_rate_estimate_error << " / "
                                        << d.max_rate_estimate_error << " rad/s");
    CHECK(k.status == Status::Ok);
    CHECK_FALSE(k.aborted);
    // Measured (seed 11): RMS 1.44e-4 against 1.64e-4 rad; the worst single angle is worse (9.1e-4 against
    // 5.8e-4 rad: the filters follow the ball-contact transient of the kick leg later than the low-pass offset).
    CHECK(k.rms_angle_estimate_error < d.rms_angle_estimate_error);
    CHECK(k.max_angle_estimate_error < 0.002);
    // The plant's joints reach each command in the cycle it arrives, so the delayed command's backward differences
    // are its true rates; the Kalman rates may only add a little noise to them.
    CHECK(k.rms_rate_estimate_error < 0.05);
  }
}

namespace {
void corruptSensors(long cycle, kickdyn::SensorInput<double>& input) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  if (cycle == 40) input.joint_angles(3) = nan;
  if (cycle == 41) input.joint_angles(5) = inf;
  if (cycle == 42) input.joint_angles(7) = 10.0;  // far beyond every joint's limit
  if (cycle == 43) input.gyro.x() = nan;
  if (cycle == 44) input.gyro.y() = 100.0;  // beyond the gyro's range
  if (cycle >= 150 && cycle < 153) input.joint_angles.setConstant(nan);
}
Eigen::Index g_drifting_coordinate = 0;
void driftingSensor(long cycle, kickdyn::SensorInput<double>& input) {
  // One sensor drifting off its joint by 0.01 rad per cycle from cycle 120 on (inside its limits until the abort).
  if (cycle >= 120) input.joint_angles(g_drifting_coordinate) += 0.01 * static_cast<double>(cycle - 119);
}
}  // namespace

TEST_CASE("rejected sensor values leave a finite estimate and a completed kick", "[engine][estimation]") {
  KickEngine<double> engine(configWith(BalancerKind::Preview, KickFoot::Right, JointEstimateKind::Kalman));
  REQUIRE(engine.start(defaultRequest(KickFoot::Right)) == Status::Ok);
  const auto summary = kickdyn::runKick(engine, 13U, static_cast<kickdyn::KickRunLog<double>*>(nullptr), corruptSensors);
  CHECK(summary.sensor_rejections >= 8);
  CHECK(summary.status == Status::Ok);
  CHECK_FALSE(summary.aborted);
  CHECK(std::isfinite(summary.max_angle_estimate_error));
  CHECK(summary.max_angle_estimate_error < 0.01);
  CHECK(engine.estimatedAngles().allFinite());
  CHECK(engine.estimatedRates().allFinite());
}

TEST_CASE("a sensor drifting off the commanded motion aborts the kick (divergence)", "[engine][estimation]") {
  for (const JointEstimateKind estimate : {JointEstimateKind::Kalman, JointEstimateKind::DelayedCommand}) {
    KickEngine<double> engine(configWith(BalancerKind::Preview, KickFoot::Right, estimate));
    g_drifting_coordinate = *engine.model().coordinateIndex("LKneePitch");  // the support knee of a right kick
    REQUIRE(engine.start(defaultRequest(KickFoot::Right)) == Status::Ok);
    kickdyn::KickRunLog<double> log;
    const auto summary = kickdyn::runKick(engine, 17U, &log, driftingSensor);
    CHECK(summary.aborted);
    CHECK(summary.status == Status::BalanceLost);
    // 0.35 rad of drift after 35 cycles, then abort_cycles = 3 (the filters follow the drift a little, which delays
    // the divergence check): the abort within 60 cycles, then the abort path (0.6 s).
    CHECK(summary.cycles < 120 + 60 + 60);  // measured 228
    bool finite = true;
    for (const auto& row : log.rows) {
      for (double value : row) finite = finite && std::isfinite(value);
    }
    CHECK(finite);
    CHECK(engine.phase() == kickdyn::KickPhase::Abort);
  }
}
