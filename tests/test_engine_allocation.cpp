// KickEngine::update() allocates nothing, with either balancer, through every phase, for float and double, also
// with rejected sensor values and on the abort path.
#include "support/no_allocation.hpp"

#include <catch2/catch.hpp>

#include "kickdyn/engine/kick_engine.hpp"

#include <limits>

TEMPLATE_TEST_CASE("kick engine update() does not allocate", "[engine][allocation]", float, double) {
  using Scalar = TestType;
  for (const kickdyn::BalancerKind balancer : {kickdyn::BalancerKind::Preview, kickdyn::BalancerKind::Lqr}) {
    kickdyn::KickEngineConfig<Scalar> config;
    config.balancer = balancer;
    kickdyn::KickEngine<Scalar> engine(config);
    kickdyn::SensorInput<Scalar> input = engine.makeSensorInput();
    kickdyn::JointCommands<Scalar> commands = engine.makeCommands();
    kickdyn::KickRequest<Scalar> request;
    request.ball << Scalar(0.15), Scalar(-0.09);  // nao_kick's default ball
    std::size_t violations = 0;
    {
      kickdyn::test::NoAllocationScope scope;
      REQUIRE(engine.start(request) == kickdyn::Status::Ok);
      const auto cycles = static_cast<long>(engine.totalDuration() / engine.cycleTime());
      for (long k = 0; k < cycles; ++k) {
        input.joint_angles = commands.angles;  // an ideal plant without delay
        if (k == 50) input.joint_angles(0) = std::numeric_limits<Scalar>::quiet_NaN();
        if (k == cycles - 20) input.gyro.x() = Scalar(5);  // falls: abort path
        static_cast<void>(engine.update(input, commands));
      }
      violations = scope.violations();
    }
    CHECK(violations == 0);
    CHECK(commands.angles.allFinite());
  }
}
