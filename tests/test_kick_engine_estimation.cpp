// The kick engine's cycle on the built-in plant: its joint-motion estimate (the Kalman JointMotionEstimator of
// Wenk & Röfer 2014, Sect. 3.1, the default) against the plant's true joint motion and true ZMP; a diverging
// estimate (a persistent sensor bias, a drifting sensor) leads to the abort path; no command moves a joint faster
// than its velocity limit, the abort blend included.
//
// Truth: SimulatedPlant's motion (each joint at the command that arrives, backward differences), its ZMP by inverse
// dynamics of that motion, its gyro from the torso's rotation over the cycle; the engine sees only the noisy angles
// and gyro and its own commands. The velocity limits are read from the robot description (URDF5 numbers,
// NAO_FACTS §2), not from the engine.
#include <catch2/catch.hpp>

#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/kick_run.hpp"
#include "kickdyn/engine/simulated_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace kick_engine_estimation_test {

using kickdyn::BalancerKind;
using kickdyn::JointEstimateKind;
using kickdyn::KickEngine;
using kickdyn::KickEngineConfig;
using kickdyn::KickFoot;
using kickdyn::KickPhase;
using kickdyn::KickRequest;
using kickdyn::Status;

template <typename Scalar>
KickEngineConfig<Scalar> engineConfig(BalancerKind balancer, KickFoot foot, JointEstimateKind kind) {
  KickEngineConfig<Scalar> config;
  config.balancer = balancer;
  config.kick_foot = foot;
  config.joint_estimate = kind;
  return config;
}

/// nao_kick's default request (ball (0.15, −0.09) for the right foot, 0°, T = 0.9 s, v = 1 m/s), mirrored.
template <typename Scalar>
KickRequest<Scalar> defaultRequest(KickFoot foot) {
  KickRequest<Scalar> request;
  request.kick_foot = foot;
  request.ball = Eigen::Matrix<Scalar, 2, 1>(Scalar(0.15), Scalar(foot == KickFoot::Left ? 0.09 : -0.09));
  request.direction = KickRequest<Scalar>::directionFromDegrees(Scalar(0));
  request.duration = Scalar(0.9);
  request.speed = Scalar(1);
  return request;
}

/// Errors of the engine's estimate against the plant's motion at the instant the sensors show, over a whole kick.
struct EstimateErrors {
  double worst_angle = 0;         // [rad]
  double worst_rate = 0;          // [rad/s]
  double rms_rate = 0;            // [rad/s] over joints and cycles
  double worst_zmp = 0;           // [m]
  double rms_zmp = 0;             // [m]
  bool completed = false;
};

template <typename Scalar>
EstimateErrors measureEstimate(KickEngine<Scalar>& engine, unsigned seed) {
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  kickdyn::SimulatedPlant<Scalar> plant(engine.model(), engine.stance(), engine.cycleTime(), engine.commandDelay(),
                                        engine.torsoLinkIndex(), engine.kickLinkIndex(), seed);
  kickdyn::SensorInput<Scalar> input = engine.makeSensorInput();
  kickdyn::JointCommands<Scalar> commands = engine.makeCommands();
  EstimateErrors errors;
  double rate_sum = 0, zmp_sum = 0;
  long samples = 0;
  const long cycles = static_cast<long>(std::ceil(double(engine.totalDuration() / engine.cycleTime()))) + 5;
  for (long k = 0; k < cycles; ++k) {
    plant.sense(input);
    const VectorX true_q = plant.angles();
    const VectorX true_qd = plant.rates();
    const Eigen::Matrix<Scalar, 2, 1> true_zmp = plant.zmp();
    const Status status = engine.update(input, commands);
    REQUIRE((status == Status::Ok || status == Status::SensorRejected));
    plant.step(commands);
    const double angle = double((engine.estimatedAngles() - true_q).cwiseAbs().maxCoeff());
    const double rate = double((engine.estimatedRates() - true_qd).cwiseAbs().maxCoeff());
    const double zmp = double((engine.telemetry().estimated_zmp - true_zmp).norm());
    errors.worst_angle = std::max(errors.worst_angle, angle);
    errors.worst_rate = std::max(errors.worst_rate, rate);
    errors.worst_zmp = std::max(errors.worst_zmp, zmp);
    rate_sum += double((engine.estimatedRates() - true_qd).squaredNorm()) / double(true_qd.size());
    zmp_sum += zmp * zmp;
    ++samples;
    if (engine.phase() == KickPhase::Done) {
      errors.completed = true;
      break;
    }
  }
  errors.rms_rate = std::sqrt(rate_sum / double(samples));
  errors.rms_zmp = std::sqrt(zmp_sum / double(samples));
  return errors;
}

// Tolerances (docs/engine.md, "Each cycle"): bounds any usable estimate must meet (the support sole is 150 × 89 mm);
// the measured errors, and those of the delayed-command estimate, are printed.
constexpr double kAngleTolerance = 0.01;     // [rad]: 20 σ of the angle sensor (5e-4 rad)
constexpr double kRateTolerance = 1.0;       // [rad/s], worst joint and cycle
constexpr double kZmpRmsTolerance = 0.005;   // [m]
constexpr double kZmpMaxTolerance = 0.03;    // [m]

}  // namespace kick_engine_estimation_test

using namespace kick_engine_estimation_test;

TEMPLATE_TEST_CASE("kick engine: the Kalman estimate follows the plant's true joint motion and ZMP", "[engine]",
                   float, double) {
  using Scalar = TestType;
  for (const BalancerKind balancer : {BalancerKind::Preview, BalancerKind::Lqr}) {
    for (const KickFoot foot : {KickFoot::Right, KickFoot::Left}) {
      CAPTURE(balancer == BalancerKind::Lqr ? "lqr" : "preview", foot == KickFoot::Left ? "left" : "right");
      KickEngine<Scalar> engine(engineConfig<Scalar>(balancer, foot, JointEstimateKind::Kalman));
      REQUIRE(engine.start(defaultRequest<Scalar>(foot)) == Status::Ok);
      const EstimateErrors kalman = measureEstimate(engine, 42U);
      CAPTURE(kalman.worst_angle, kalman.worst_rate, kalman.rms_rate, kalman.worst_zmp, kalman.rms_zmp);
      CHECK(kalman.completed);
      CHECK(kalman.worst_angle < kAngleTolerance);
      CHECK(kalman.worst_rate < kRateTolerance);
      CHECK(kalman.rms_zmp < kZmpRmsTolerance);
      CHECK(kalman.worst_zmp < kZmpMaxTolerance);
      KickEngine<Scalar> simple(engineConfig<Scalar>(balancer, foot, JointEstimateKind::DelayedCommand));
      REQUIRE(simple.start(defaultRequest<Scalar>(foot)) == Status::Ok);
      const EstimateErrors delayed = measureEstimate(simple, 42U);
      CAPTURE(delayed.worst_rate, delayed.rms_rate, delayed.worst_zmp, delayed.rms_zmp);
      WARN("kalman: angle " << kalman.worst_angle << " rate " << kalman.worst_rate << " / RMS " << kalman.rms_rate
                            << " zmp " << kalman.worst_zmp << " / RMS " << kalman.rms_zmp << "; delayed command: angle "
                            << delayed.worst_angle << " rate " << delayed.worst_rate << " / RMS " << delayed.rms_rate
                            << " zmp " << delayed.worst_zmp << " / RMS " << delayed.rms_zmp);
      CHECK(delayed.completed);
    }
  }
}

namespace kick_engine_estimation_test {

Eigen::Index g_biased_joint = 0;  // the coordinate the tampers below corrupt
constexpr long kBiasStart = 120;  // cycle (the shift phase: 100 cycles of 10 ms)

void persistentBias(long cycle, kickdyn::SensorInput<double>& input) {
  if (cycle >= kBiasStart) {
    input.joint_angles(g_biased_joint) += 0.5;  // [rad], within the sensor check's 0.2 rad beyond the limits
  }
}
void drift(long cycle, kickdyn::SensorInput<double>& input) {
  if (cycle >= kBiasStart) {
    input.joint_angles(g_biased_joint) += 0.01 * double(cycle - kBiasStart);  // 1 rad/s: the sensor runs away
  }
}

}  // namespace kick_engine_estimation_test

TEST_CASE("kick engine: a diverging estimate (sensor bias, drift) takes the abort path", "[engine]") {
  for (const BalancerKind balancer : {BalancerKind::Preview, BalancerKind::Lqr}) {
    for (auto* tamper : {&persistentBias, &drift}) {
      CAPTURE(balancer == BalancerKind::Lqr ? "lqr" : "preview", tamper == &drift ? "drift" : "bias");
      auto config = engineConfig<double>(balancer, KickFoot::Right, JointEstimateKind::Kalman);
      config.abort_margin = 10.0;  // the ZMP check must not fire first: the divergence check is under test
      KickEngine<double> engine(config);
      // The bias on the support knee (its leg's combined filter); the drift on an arm (a joint's own filter), where
      // it does not move the LQR's ZMP while it builds up.
      g_biased_joint = *engine.model().coordinateIndex(tamper == &drift ? "LShoulderPitch" : "LKneePitch");
      REQUIRE(engine.start(defaultRequest<double>(KickFoot::Right)) == Status::Ok);
      kickdyn::KickRunLog<double> log;
      const auto summary = kickdyn::runKick(engine, 9U, &log, tamper);
      CHECK(summary.aborted);
      CHECK(summary.status == Status::BalanceLost);
      CHECK(engine.phase() == KickPhase::Abort);
      // Detected within abort_cycles (3) cycles of exceeding max_joint_deviation (0.35 rad): at once for the bias;
      // for the drift, the estimate's distance from the sensor and from the command add up to the bias, so one of
      // them passes 0.35 rad by 0.7 rad of drift (70 cycles) at the latest.
      const long latest = kBiasStart + (tamper == &drift ? 70 : 1) + config.abort_cycles;
      long first_abort = -1;
      for (std::size_t row = 0; row < log.rows.size(); ++row) {
        if (log.rows[row][1] == double(static_cast<int>(KickPhase::Abort))) {
          first_abort = static_cast<long>(row);
          break;
        }
      }
      CHECK(first_abort > kBiasStart);
      CHECK(first_abort <= latest);
      // The engine's outputs stay finite (the plant's own true ZMP may not, once the commands blend to the stance).
      const std::size_t first_command = log.rows.front().size() - static_cast<std::size_t>(engine.stance().size());
      for (const auto& row : log.rows) {
        REQUIRE(std::isfinite(row[4]));  // estimated ZMP
        REQUIRE(std::isfinite(row[5]));
        for (std::size_t i = first_command; i < row.size(); ++i) {
          REQUIRE(std::isfinite(row[i]));
        }
      }
    }
  }
}

namespace kick_engine_estimation_test {

void fallsOver(long cycle, kickdyn::SensorInput<double>& input) {
  if (cycle > 150) {
    input.gyro << 3.0, 0.0, 0.0;  // the torso tips over at 3 rad/s while the foot is up: abort
  }
}

/// Largest |q_cmd(k+1) − q_cmd(k)| / (v_max·Δt) over the log's joint commands (the first against the stance).
double worstStepRatio(const KickEngine<double>& engine, const kickdyn::KickRunLog<double>& log) {
  const Eigen::Index n = engine.model().numCoordinates();
  Eigen::VectorXd limit(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const kickdyn::JointDescription* joint = engine.description().findJoint(engine.model().coordinateName(i));
    REQUIRE(joint != nullptr);
    limit(i) = joint->velocity_limit * double(engine.cycleTime());
  }
  Eigen::VectorXd previous = engine.stance();
  double worst = 0;
  for (const auto& row : log.rows) {
    const std::size_t first = row.size() - static_cast<std::size_t>(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double command = row[first + static_cast<std::size_t>(i)];
      worst = std::max(worst, std::abs(command - previous(i)) / limit(i));
      previous(i) = command;
    }
  }
  return worst;
}

}  // namespace kick_engine_estimation_test

TEST_CASE("kick engine: no command moves a joint faster than its velocity limit", "[engine]") {
  for (const BalancerKind balancer : {BalancerKind::Preview, BalancerKind::Lqr}) {
    for (const KickFoot foot : {KickFoot::Right, KickFoot::Left}) {
      CAPTURE(balancer == BalancerKind::Lqr ? "lqr" : "preview", foot == KickFoot::Left ? "left" : "right");
      KickEngine<double> engine(engineConfig<double>(balancer, foot, JointEstimateKind::Kalman));
      REQUIRE(engine.start(defaultRequest<double>(foot)) == Status::Ok);
      kickdyn::KickRunLog<double> log;
      const auto summary = kickdyn::runKick(engine, 42U, &log);
      CHECK(summary.status == Status::Ok);
      CHECK(worstStepRatio(engine, log) <= 1.0 + 1e-9);
    }
    // The abort blend of a lifted foot back to the stance, and a kick held to a fifth of the limits (the limiter
    // must bind and count).
    KickEngine<double> falling(engineConfig<double>(balancer, KickFoot::Right, JointEstimateKind::Kalman));
    REQUIRE(falling.start(defaultRequest<double>(KickFoot::Right)) == Status::Ok);
    kickdyn::KickRunLog<double> log;
    const auto aborted = kickdyn::runKick(falling, 5U, &log, &fallsOver);
    CHECK(aborted.aborted);
    CHECK(worstStepRatio(falling, log) <= 1.0 + 1e-9);

    auto slow_config = engineConfig<double>(balancer, KickFoot::Right, JointEstimateKind::Kalman);
    slow_config.velocity_limit_scale = 0.2;
    KickEngine<double> slow(slow_config);
    REQUIRE(slow.start(defaultRequest<double>(KickFoot::Right)) == Status::Ok);
    const auto limited = kickdyn::runKick(slow, 5U, &log);
    CHECK(limited.rate_limited_cycles > 0);
    CHECK(limited.max_rate_limited_joints > 0);
    CHECK(worstStepRatio(slow, log) <= 0.2 + 1e-9);
  }
}

TEST_CASE("kick engine: the LQR's default kick by estimate and velocity limit (diagnostic, prints)", "[.diag]") {
  for (const JointEstimateKind kind : {JointEstimateKind::Kalman, JointEstimateKind::DelayedCommand}) {
    for (const double scale : {1.0, 100.0}) {
      auto config = engineConfig<double>(BalancerKind::Lqr, KickFoot::Right, kind);
      config.velocity_limit_scale = scale;
      KickEngine<double> engine(config);
      REQUIRE(engine.start(defaultRequest<double>(KickFoot::Right)) == Status::Ok);
      const auto summary = kickdyn::runKick(engine, 42U);
      WARN((kind == JointEstimateKind::Kalman ? "kalman" : "delayed") << " scale " << scale << ": status "
           << kickdyn::statusName(summary.status) << " after " << summary.cycles << " cycles, rate-limited cycles "
           << summary.rate_limited_cycles << ", foot error " << summary.max_foot_error << ", true margin "
           << summary.min_true_support_margin << ", estimate vs true ZMP max " << summary.max_estimate_zmp_error
           << " RMS " << summary.rms_estimate_zmp_error);
    }
  }
}
