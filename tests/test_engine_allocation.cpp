// KickEngine::update() allocates nothing, with either balancer, through every phase, for float and double, also
// with rejected sensor values and on the abort path, with the Kalman estimate and the delayed command, and with
// the per-cycle rate limit engaging (command_rate_scale 0.05); start() neither, for a 0°, a 50° and an 80° kick
// (their re-timing for the joints' velocity limits included), nor when it refuses a kick whose joint rates stay
// over the limits (refuse_joint_rate_overrun). The commands stay finite in every cycle.
#include "support/no_allocation.hpp"

#include <catch2/catch.hpp>

#include "kickdyn/engine/kick_engine.hpp"

#include <limits>

TEMPLATE_TEST_CASE("kick engine update() does not allocate", "[engine][allocation]", float, double) {
  using Scalar = TestType;
  struct Kick {
    double x, y, degrees;  // right foot
  };
  // nao_kick's default ball; a steep 50° kick (the steep profile); an 80° kick (the sole rolling in the wind-up).
  // start() re-times each of them for the joints' velocity limits (several rebuilds of the curve), also inside the
  // scope.
  const Kick kicks[3] = {{0.15, -0.09, 0.0}, {0.21, -0.06, 50.0}, {0.16, -0.06, 80.0}};
  for (const kickdyn::BalancerKind balancer : {kickdyn::BalancerKind::Preview, kickdyn::BalancerKind::Lqr})
  for (const kickdyn::JointEstimateKind estimate :
       {kickdyn::JointEstimateKind::Kalman, kickdyn::JointEstimateKind::DelayedCommand})
  for (const Scalar rate_scale : {Scalar(1), Scalar(0.05)})
  for (const Kick& kick : kicks) {
    CAPTURE(balancer == kickdyn::BalancerKind::Lqr ? "lqr" : "preview", static_cast<double>(rate_scale), kick.degrees);
    kickdyn::KickEngineConfig<Scalar> config;
    config.balancer = balancer;
    config.joint_estimate = estimate;
    config.command_rate_scale = rate_scale;
    kickdyn::KickEngine<Scalar> engine(config);
    kickdyn::SensorInput<Scalar> input = engine.makeSensorInput();
    kickdyn::JointCommands<Scalar> commands = engine.makeCommands();
    kickdyn::KickRequest<Scalar> request;
    request.ball << Scalar(kick.x), Scalar(kick.y);
    request.direction = kickdyn::KickRequest<Scalar>::directionFromDegrees(Scalar(kick.degrees));
    std::size_t violations = 0;
    bool finite = true;
    {
      kickdyn::test::NoAllocationScope scope;
      REQUIRE(engine.start(request) == kickdyn::Status::Ok);
      const auto cycles = static_cast<long>(engine.totalDuration() / engine.cycleTime());
      for (long k = 0; k < cycles; ++k) {
        input.joint_angles = commands.angles;  // an ideal plant without delay
        if (k == 50) input.joint_angles(0) = std::numeric_limits<Scalar>::quiet_NaN();
        if (k == 60) input.gyro.y() = std::numeric_limits<Scalar>::infinity();
        if (k == 61) input.gyro.y() = Scalar(0);
        // In the kick phase: a joint angle far beyond its limit, then every angle NaN for three cycles.
        if (k == 140) input.joint_angles(3) = Scalar(50);
        if (k >= 150 && k < 153) input.joint_angles.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
        if (k == cycles - 20) input.gyro.x() = Scalar(5);  // falls: abort path
        static_cast<void>(engine.update(input, commands));
        finite = finite && commands.angles.allFinite();
      }
      violations = scope.violations();
    }
    CHECK(violations == 0);
    CHECK(finite);
  }
}

TEMPLATE_TEST_CASE("kick engine start() refusing a joint-rate overrun does not allocate", "[engine][allocation]", float,
                   double) {
  // refuse_joint_rate_overrun: an 80° kick whose re-timing ends with the predicted joint rates at ≈ 1.25 of the
  // limits (test_kick_engine.cpp, the 80° grid) is refused, the engine stays idle and keeps standing, and the next
  // request (the 80° grid's ball beside it) starts: all inside the scope.
  using Scalar = TestType;
  kickdyn::KickEngineConfig<Scalar> config;
  config.refuse_joint_rate_overrun = true;
  kickdyn::KickEngine<Scalar> engine(config);
  kickdyn::SensorInput<Scalar> input = engine.makeSensorInput();
  kickdyn::JointCommands<Scalar> commands = engine.makeCommands();
  kickdyn::KickRequest<Scalar> overrun;
  overrun.ball << Scalar(0.165), Scalar(-0.06);
  overrun.direction = kickdyn::KickRequest<Scalar>::directionFromDegrees(Scalar(80));
  kickdyn::KickRequest<Scalar> within = overrun;
  within.ball.y() = Scalar(-0.0575);
  kickdyn::Status refused = kickdyn::Status::Ok;
  kickdyn::Status started = kickdyn::Status::InvalidInput;
  kickdyn::KickPhase after_refusal = kickdyn::KickPhase::Done;
  bool within_limits = true;
  std::size_t violations = 0;
  {
    kickdyn::test::NoAllocationScope scope;
    refused = engine.start(overrun);
    after_refusal = engine.phase();
    within_limits = engine.jointRatesWithinLimits();
    for (int k = 0; k < 10; ++k) {
      input.joint_angles = commands.angles;
      static_cast<void>(engine.update(input, commands));
    }
    started = engine.start(within);
    violations = scope.violations();
  }
  CHECK(refused == kickdyn::Status::JointRatesExceeded);
  CHECK(after_refusal == kickdyn::KickPhase::Idle);
  CHECK_FALSE(within_limits);
  CHECK(engine.jointRateRatio() <= Scalar(1));
  CHECK(started == kickdyn::Status::Ok);
  CHECK(violations == 0);
  CHECK(commands.angles.allFinite());
}
