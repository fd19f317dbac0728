#include <catch2/catch.hpp>

#include "kickdyn/control/finite_horizon_lqr.hpp"
#include "kickdyn/control/zmp_lqr_balancer.hpp"
#include "support/approx.hpp"
#include "support/lqr_reference.hpp"
#include "support/test_subset.hpp"

#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using kickdyn::Status;
using kickdyn::test::IsApprox;

namespace {

using Derivatives = kickdyn::SupportLegZmpDerivatives<double>;

/// Physically motivated ZMP derivatives of a standing robot (cart-table-like): the pair angle moves the ZMP by
/// 0.08–0.35 m/rad, mostly along y for roll and x for pitch with up to 30 % cross-coupling, either sign; the pair
/// acceleration moves it the other way, ∂p/∂θ̈ ≈ −(z/g)·∂p/∂θ with z in [0.15, 0.3] m (±30 %); ∂p/∂θ̇ small. The
/// hip and ankle columns are split at random so that only the paired sums (β = −1) are physical.
std::vector<Derivatives> cartTableLikeDerivatives(int count, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Derivatives> samples;
  for (int i = 0; i < count; ++i) {
    Derivatives d;
    const double height = 0.225 + 0.075 * uniform(random);
    for (int pair = 0; pair < 2; ++pair) {
      const int mainAxis = pair == 0 ? 1 : 0;
      Eigen::Vector2d dp;
      dp(mainAxis) = (0.215 + 0.135 * uniform(random)) * (uniform(random) > 0 ? 1.0 : -1.0);
      dp(1 - mainAxis) = 0.3 * uniform(random) * dp(mainAxis);
      Eigen::Matrix<double, 2, 3> paired;
      paired.col(0) = dp;
      paired.col(1) = 0.02 * Eigen::Vector2d(uniform(random), uniform(random));
      paired.col(2) = -(height / 9.81) * (1.0 + 0.3 * uniform(random)) * dp;
      const Eigen::Matrix<double, 2, 3> hip = 0.2 * kickdyn::test::randomMatrix(random, 2, 3);
      (pair == 0 ? d.hip_roll : d.hip_pitch) = hip;
      (pair == 0 ? d.ankle_roll : d.ankle_pitch) = hip - paired;  // hip + β·ankle = paired with β = −1
    }
    samples.push_back(d);
  }
  return samples;
}

double closedLoopSpectralRadius(kickdyn::ZmpLqrBalancer<double>& balancer, const Derivatives& d) {
  kickdyn::ZmpLqrBalancerStep<double> step;
  balancer.reset();
  REQUIRE(balancer.update(d, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), step) == Status::Ok);
  const Eigen::Matrix<double, 6, 6> loop = balancer.A() - balancer.B() * step.gain;
  return kickdyn::test::spectralRadius(loop);
}

/// ZMP change of one cycle from the joint-wise derivatives and the joint motion each joint really makes: hip by the
/// pair motion, ankle by β times it, each integrated exactly under constant jerk (the truth for eqs. (11)–(14)).
Eigen::Vector2d linearisedZmpChange(const Derivatives& d, double dt, double betaRoll, double betaPitch,
                                    const Eigen::Vector2d& velocity, const Eigen::Vector2d& acceleration,
                                    const Eigen::Vector2d& jerk) {
  const Eigen::Vector2d dTheta = dt * velocity + dt * dt / 2 * acceleration + dt * dt * dt / 6 * jerk;
  const Eigen::Vector2d dThetaDot = dt * acceleration + dt * dt / 2 * jerk;
  const Eigen::Vector2d dThetaDdot = dt * jerk;
  const auto joint = [&](const Eigen::Matrix<double, 2, 3>& columns, int pair, double factor) {
    return Eigen::Vector2d(columns.col(0) * factor * dTheta(pair) + columns.col(1) * factor * dThetaDot(pair) +
                           columns.col(2) * factor * dThetaDdot(pair));
  };
  return joint(d.hip_roll, 0, 1.0) + joint(d.ankle_roll, 0, betaRoll) + joint(d.hip_pitch, 1, 1.0) +
         joint(d.ankle_pitch, 1, betaPitch);
}

}  // namespace

TEST_CASE("balancer model equals the linearised ZMP change of the paired joints (eqs. (11)-(14), corrected)",
          "[balancer]") {
  std::mt19937 random(5);
  kickdyn::ZmpLqrBalancerParameters<double> parameters;
  parameters.roll_coupling = -0.7;
  parameters.pitch_coupling = 1.3;
  for (const Derivatives& d : cartTableLikeDerivatives(20, 17)) {
    Eigen::Matrix<double, 6, 6> A;
    Eigen::Matrix<double, 6, 2> B;
    kickdyn::ZmpLqrBalancer<double>::buildLinearModel(d, parameters, A, B);
    const Eigen::VectorXd x = kickdyn::test::randomMatrix(random, 6, 1);
    const Eigen::Vector2d u = 100.0 * kickdyn::test::randomMatrix(random, 2, 1);
    const Eigen::Matrix<double, 6, 1> next = A * x + B * u;
    const Eigen::Vector2d velocity(x(2), x(4));
    const Eigen::Vector2d acceleration(x(3), x(5));
    const double dt = parameters.dt;
    const Eigen::Vector2d expectedError =
        x.head<2>() + linearisedZmpChange(d, dt, -0.7, 1.3, velocity, acceleration, u);
    CHECK_THAT(Eigen::Vector2d(next.head<2>()), IsApprox(expectedError, 1e-15, 1e-12));
    const Eigen::Vector2d nextVelocity = velocity + dt * acceleration + dt * dt / 2 * u;
    const Eigen::Vector2d nextAcceleration = acceleration + dt * u;
    CHECK_THAT(Eigen::Vector4d(next(2), next(3), next(4), next(5)),
               IsApprox(Eigen::Vector4d(nextVelocity(0), nextAcceleration(0), nextVelocity(1), nextAcceleration(1)),
                        1e-15, 1e-12));
  }
}

TEST_CASE("balancer gain is the finite-horizon gain of its model (structured recursion vs generic and batch)",
          "[balancer]") {
  for (const Derivatives& d : cartTableLikeDerivatives(8, 21)) {
    for (const int horizon : {0, 1, 4, 100, 300}) {
      kickdyn::ZmpLqrBalancerParameters<double> parameters;
      parameters.horizon = horizon;
      kickdyn::ZmpLqrBalancer<double> balancer(parameters);
      kickdyn::ZmpLqrBalancerStep<double> step;
      REQUIRE(balancer.update(d, Eigen::Vector2d(0.01, 0.0), Eigen::Vector2d::Zero(), step) == Status::Ok);
      kickdyn::FiniteHorizonLqr<double, 6, 2> lqr;
      Eigen::Matrix<double, 2, 6> generic;
      REQUIRE(lqr.computeGain(balancer.A(), balancer.B(), balancer.Q(), balancer.R(), horizon, generic) ==
              Status::Ok);
      CHECK_THAT(Eigen::MatrixXd(step.gain), IsApprox(Eigen::MatrixXd(generic), 0.0, 1e-9));
      if (horizon <= 4) {
        const Eigen::MatrixXd batch =
            kickdyn::test::batchFirstGain(balancer.A(), balancer.B(), balancer.Q(), balancer.R(), horizon);
        CHECK_THAT(Eigen::MatrixXd(step.gain), IsApprox(batch, 0.0, 1e-7));
      }
    }
  }
}

TEST_CASE("default Q, R, horizon give a stable closed loop over many postures", "[balancer]") {
  const auto samples = cartTableLikeDerivatives(300, 2014);
  for (const double dt : {0.010, 0.012}) {  // NAO V5 (10 ms) and V6 (12 ms) motion cycles
    kickdyn::ZmpLqrBalancerParameters<double> parameters;
    parameters.dt = dt;
    kickdyn::ZmpLqrBalancer<double> balancer(parameters);
    double worst = 0.0;
    for (const Derivatives& d : samples) {
      worst = std::max(worst, closedLoopSpectralRadius(balancer, d));
    }
    INFO("dt = " << dt << ", worst spectral radius " << worst);
    CHECK(worst < 0.995);
  }
}

TEST_CASE("a short horizon can destabilise the loop (the errata's warning)", "[balancer]") {
  kickdyn::ZmpLqrBalancerParameters<double> parameters;
  parameters.horizon = 10;
  kickdyn::ZmpLqrBalancer<double> balancer(parameters);
  int unstable = 0;
  for (const Derivatives& d : cartTableLikeDerivatives(50, 3)) {
    unstable += closedLoopSpectralRadius(balancer, d) >= 1.0 ? 1 : 0;
  }
  CHECK(unstable > 0);
}

TEST_CASE("balancer drives the ZMP error of a linearised robot to zero", "[balancer]") {
  // The sanitizer run takes 3 of the 10 robots (support/test_subset.hpp): all 10 cost it about 20 s.
  for (const Derivatives& d : cartTableLikeDerivatives(kickdyn::test::subsetRun() ? 3 : 10, 99)) {
    kickdyn::ZmpLqrBalancer<double> balancer(kickdyn::ZmpLqrBalancerParameters<double>{});
    const Eigen::Vector2d demanded(0.03, -0.003);
    Eigen::Vector2d zmp = demanded + Eigen::Vector2d(0.015, -0.01);
    kickdyn::ZmpLqrBalancerStep<double> step;
    Eigen::Vector2d angle = Eigen::Vector2d::Zero();
    for (int cycle = 0; cycle < 1000; ++cycle) {
      const Eigen::Vector2d velocity = balancer.pairVelocity();
      const Eigen::Vector2d acceleration = balancer.pairAcceleration();
      REQUIRE(balancer.update(d, zmp, demanded, step) == Status::Ok);
      zmp += linearisedZmpChange(d, 0.01, -1.0, -1.0, velocity, acceleration, step.jerk);
      angle += 0.01 * velocity + 0.00005 * acceleration + 0.01 * 0.01 * 0.01 / 6 * step.jerk;
    }
    CHECK((zmp - demanded).norm() < 1e-6);
    CHECK_THAT(step.pair_angle, IsApprox(angle, 1e-12, 1e-9));
    CHECK(step.hip_roll_offset == step.pair_angle(0));
    CHECK(step.ankle_roll_offset == -step.pair_angle(0));
    CHECK(step.hip_pitch_offset == step.pair_angle(1));
    CHECK(step.ankle_pitch_offset == -step.pair_angle(1));
  }
}

TEMPLATE_TEST_CASE("balancer in float follows double", "[balancer]", float, double) {
  const Derivatives d = cartTableLikeDerivatives(1, 8).front();
  kickdyn::SupportLegZmpDerivatives<TestType> cast;
  cast.hip_pitch = d.hip_pitch.cast<TestType>();
  cast.ankle_pitch = d.ankle_pitch.cast<TestType>();
  cast.hip_roll = d.hip_roll.cast<TestType>();
  cast.ankle_roll = d.ankle_roll.cast<TestType>();
  kickdyn::ZmpLqrBalancer<TestType> balancer(kickdyn::ZmpLqrBalancerParameters<TestType>{});
  kickdyn::ZmpLqrBalancer<double> reference(kickdyn::ZmpLqrBalancerParameters<double>{});
  kickdyn::ZmpLqrBalancerStep<TestType> step;
  kickdyn::ZmpLqrBalancerStep<double> expected;
  const Eigen::Matrix<TestType, 2, 1> zmp(TestType(0.01), TestType(-0.02));
  REQUIRE(balancer.update(cast, zmp, Eigen::Matrix<TestType, 2, 1>::Zero(), step) == Status::Ok);
  REQUIRE(reference.update(d, zmp.template cast<double>(), Eigen::Vector2d::Zero(), expected) == Status::Ok);
  const double tolerance = std::is_same<TestType, float>::value ? 1e-3 : 1e-12;
  CHECK_THAT(Eigen::MatrixXd(step.gain.template cast<double>()),
             IsApprox(Eigen::MatrixXd(expected.gain), 0.0, tolerance));
  CHECK_THAT(Eigen::Vector2d(step.jerk.template cast<double>()), IsApprox(expected.jerk, 0.0, tolerance));
}

TEST_CASE("support-leg derivative adapter picks the four joints' columns", "[balancer]") {
  std::mt19937 random(1);
  const Eigen::Matrix<double, 2, Eigen::Dynamic> dq = kickdyn::test::randomMatrix(random, 2, 9);
  const Eigen::MatrixXd dqd = kickdyn::test::randomMatrix(random, 2, 9);
  const Eigen::Matrix<double, 2, Eigen::Dynamic> dqdd = kickdyn::test::randomMatrix(random, 2, 9);
  kickdyn::SupportLegJointColumns columns;
  columns.hip_pitch = 3;
  columns.ankle_pitch = 5;
  columns.hip_roll = 2;
  columns.ankle_roll = 8;
  Derivatives d;
  REQUIRE(kickdyn::extractSupportLegZmpDerivatives<double>(dq, dqd, dqdd, columns, d) == Status::Ok);
  CHECK(d.hip_pitch.col(0) == dq.col(3));
  CHECK(d.hip_pitch.col(1) == dqd.col(3));
  CHECK(d.hip_pitch.col(2) == dqdd.col(3));
  CHECK(d.ankle_pitch.col(0) == dq.col(5));
  CHECK(d.hip_roll.col(1) == dqd.col(2));
  CHECK(d.ankle_roll.col(2) == dqdd.col(8));

  const Derivatives before = d;
  columns.ankle_roll = 9;
  CHECK(kickdyn::extractSupportLegZmpDerivatives<double>(dq, dqd, dqdd, columns, d) == Status::DimensionMismatch);
  columns.ankle_roll = -1;
  CHECK(kickdyn::extractSupportLegZmpDerivatives<double>(dq, dqd, dqdd, columns, d) == Status::DimensionMismatch);
  columns.ankle_roll = 8;
  CHECK(kickdyn::extractSupportLegZmpDerivatives<double>(dq, dqd.leftCols(8), dqdd, columns, d) ==
        Status::DimensionMismatch);
  CHECK(kickdyn::extractSupportLegZmpDerivatives<double>(Eigen::MatrixXd(3, 9), dqd, dqdd, columns, d) ==
        Status::DimensionMismatch);
  Eigen::MatrixXd poisoned = dqd;
  poisoned(1, 5) = std::numeric_limits<double>::quiet_NaN();
  CHECK(kickdyn::extractSupportLegZmpDerivatives<double>(dq, poisoned, dqdd, columns, d) == Status::InvalidInput);
  poisoned(1, 5) = 0.0;
  poisoned(0, 0) = std::numeric_limits<double>::quiet_NaN();  // an unused column may hold anything
  CHECK(kickdyn::extractSupportLegZmpDerivatives<double>(dq, poisoned, dqdd, columns, d) == Status::Ok);
  CHECK(d.hip_pitch == before.hip_pitch);
}

TEST_CASE("balancer refuses bad parameters and bad cycle input", "[balancer]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto refused = [](auto change, const char* name) {
    kickdyn::ZmpLqrBalancerParameters<double> parameters;
    change(parameters);
    try {
      kickdyn::ZmpLqrBalancer<double> balancer(parameters);
      FAIL("accepted bad " << name);
    } catch (const std::invalid_argument& error) {
      CHECK(std::string(error.what()).find(name) != std::string::npos);
    }
  };
  refused([](auto& p) { p.dt = 0.0; }, "dt");
  refused([&](auto& p) { p.dt = nan; }, "dt");
  refused([&](auto& p) { p.pitch_coupling = nan; }, "beta");
  refused([](auto& p) { p.error_weight = 0.0; }, "error_weight");
  refused([](auto& p) { p.velocity_weight = -1.0; }, "velocity_weight");
  refused([&](auto& p) { p.acceleration_weight = nan; }, "acceleration_weight");
  refused([](auto& p) { p.jerk_weight = 0.0; }, "jerk_weight");
  refused([](auto& p) { p.horizon = -1; }, "horizon");

  kickdyn::ZmpLqrBalancer<double> balancer(kickdyn::ZmpLqrBalancerParameters<double>{});
  const Derivatives d = cartTableLikeDerivatives(1, 4).front();
  kickdyn::ZmpLqrBalancerStep<double> step;
  REQUIRE(balancer.update(d, Eigen::Vector2d(0.01, 0.0), Eigen::Vector2d::Zero(), step) == Status::Ok);
  const Eigen::Vector2d velocity = balancer.pairVelocity();
  CHECK(balancer.update(d, Eigen::Vector2d(nan, 0.0), Eigen::Vector2d::Zero(), step) == Status::InvalidInput);
  CHECK(balancer.update(d, Eigen::Vector2d::Zero(), Eigen::Vector2d(0.0, nan), step) == Status::InvalidInput);
  Derivatives poisoned = d;
  poisoned.ankle_roll(1, 2) = std::numeric_limits<double>::infinity();
  CHECK(balancer.update(poisoned, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), step) == Status::InvalidInput);
  CHECK(balancer.pairVelocity() == velocity);
}
