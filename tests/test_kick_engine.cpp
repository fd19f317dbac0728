// The kick engine end to end on the built-in plant: both balancers, both feet, a grid of ball positions and
// directions; the ZMP inside the support polygon with a margin, the kick foot on its trajectory, contact at the
// demanded speed, the abort path, bad sensor input, the ball model and the support polygon.
//
// Runtime: each kick is about 250-300 cycles of a full multibody COM IK + ZMP; the grid below (2 balancers × 2 feet ×
// 2 ball positions × 4 directions = 32 kicks, double) runs in well under a minute in Release. float is exercised on
// one kick per balancer.
#include <catch2/catch.hpp>

#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/kick_run.hpp"
#include "kickdyn/engine/kick_strength.hpp"
#include "kickdyn/engine/support_polygon.hpp"

#include <array>
#include <cmath>
#include <limits>

using kickdyn::BalancerKind;
using kickdyn::KickEngine;
using kickdyn::KickEngineConfig;
using kickdyn::KickFoot;
using kickdyn::KickRequest;
using kickdyn::Status;

namespace {

template <typename Scalar>
KickEngineConfig<Scalar> configFor(BalancerKind balancer, KickFoot foot) {
  KickEngineConfig<Scalar> config;
  config.balancer = balancer;
  config.kick_foot = foot;
  return config;
}

/// A right-foot request mirrored to the left foot when needed (y and the direction angle flip).
template <typename Scalar>
KickRequest<Scalar> requestFor(KickFoot foot, double x, double y, double degrees) {
  const double mirror = foot == KickFoot::Left ? -1.0 : 1.0;
  KickRequest<Scalar> request;
  request.kick_foot = foot;
  request.ball = Eigen::Matrix<Scalar, 2, 1>(Scalar(x), Scalar(mirror * y));
  request.direction = KickRequest<Scalar>::directionFromDegrees(Scalar(mirror * degrees));
  request.duration = Scalar(0.9);
  request.speed = Scalar(1);
  return request;
}

// Tolerances stated in docs/engine.md.
constexpr double kSupportMargin = 0.004;     // the true ZMP stays ≥ 4 mm inside the support polygon
constexpr double kFootTolerance = 0.003;     // kick foot within 3 mm of its (delayed) demand
constexpr double kSpeedTolerance = 0.03;     // contact speed within 3 % of the trajectory's speed at contact
constexpr double kCurveSpeedTolerance = 0.15;  // which is within 15 % of the requested speed v
constexpr std::array<double, 2> kDefaultBall = {0.15, -0.07};  // nao_kick's default --ball

bool cleanRefusal(Status status) {
  return status == Status::BallOutOfReach || status == Status::DirectionIntoSupportLeg ||
         status == Status::NoFeasibleSpeed || status == Status::Unreachable || status == Status::DurationTooShort;
}

/// Every property the issue asks of a completed kick, on the built-in plant.
void checkCompletedKick(const kickdyn::KickRunSummary<double>& summary, const KickEngine<double>& engine) {
  CHECK(summary.status == Status::Ok);
  CHECK_FALSE(summary.aborted);
  CHECK(engine.phase() == kickdyn::KickPhase::Done);
  CHECK(summary.min_true_support_margin > kSupportMargin);
  CHECK(summary.min_support_margin > 0.0);
  CHECK(summary.max_foot_error < kFootTolerance);
  CHECK(summary.contact);
  CHECK(summary.ball_contact_speed == Approx(summary.trajectory_contact_speed).epsilon(kSpeedTolerance));
  CHECK(summary.trajectory_contact_speed == Approx(summary.demanded_contact_speed).epsilon(kCurveSpeedTolerance));
}

}  // namespace

TEST_CASE("kick engine: both balancers, both feet, a grid of balls and directions", "[engine]") {
  // Directions of the paper's Sect. 4; balls in front of the kick foot. A grid point the kick leg cannot reach (or
  // whose kick line crosses the support leg) must be refused by start() with a named status and leave the engine
  // idle; every accepted one must complete with all the properties above.
  long accepted = 0;
  long refused = 0;
  for (const BalancerKind balancer : {BalancerKind::Preview, BalancerKind::Lqr}) {
    for (const KickFoot foot : {KickFoot::Right, KickFoot::Left}) {
      KickEngine<double> engine(configFor<double>(balancer, foot));
      for (const double degrees : {0.0, 25.0, 50.0, 80.0}) {
        for (const double x : {0.13, 0.15, 0.17}) {
          for (const double y : {-0.10, -0.07}) {
            CAPTURE(balancer == BalancerKind::Lqr ? "lqr" : "preview", foot == KickFoot::Left ? "left" : "right", x,
                    y, degrees);
            const kickdyn::KickPhase before = engine.phase();
            const Status started = engine.start(requestFor<double>(foot, x, y, degrees));
            if (started != Status::Ok) {
              CHECK(cleanRefusal(started));
              CHECK(engine.phase() == before);
              ++refused;
              continue;
            }
            ++accepted;
            checkCompletedKick(kickdyn::runKick(engine, 7U), engine);
          }
        }
      }
    }
  }
  WARN("grid: " << accepted << " kicks completed, " << refused << " refused by start()");
  CHECK(accepted > 0);
}

TEST_CASE("kick engine: the default request kicks with both balancers and both feet", "[engine]") {
  for (const BalancerKind balancer : {BalancerKind::Preview, BalancerKind::Lqr}) {
    for (const KickFoot foot : {KickFoot::Right, KickFoot::Left}) {
      CAPTURE(balancer == BalancerKind::Lqr ? "lqr" : "preview", foot == KickFoot::Left ? "left" : "right");
      KickEngine<double> engine(configFor<double>(balancer, foot));
      REQUIRE(engine.start(requestFor<double>(foot, kDefaultBall[0], kDefaultBall[1], 0.0)) == Status::Ok);
      checkCompletedKick(kickdyn::runKick(engine, 42U), engine);
    }
  }
}

TEMPLATE_TEST_CASE("kick engine runs in float and double", "[engine]", float, double) {
  for (const BalancerKind balancer : {BalancerKind::Preview, BalancerKind::Lqr}) {
    KickEngine<TestType> engine(configFor<TestType>(balancer, KickFoot::Right));
    REQUIRE(engine.start(requestFor<TestType>(KickFoot::Right, kDefaultBall[0], kDefaultBall[1], 0.0)) == Status::Ok);
    const auto summary = kickdyn::runKick(engine, 3U);
    CHECK(summary.status == Status::Ok);
    CHECK(summary.min_true_support_margin > kSupportMargin);
    CHECK(summary.contact);
  }
}

namespace {
void nanEverySeventhCycle(long cycle, kickdyn::SensorInput<double>& input) {
  if (cycle % 7 == 3) {
    input.joint_angles(2) = std::numeric_limits<double>::quiet_NaN();
  } else if (cycle % 7 == 5) {
    input.joint_angles(4) = 50.0;  // far outside any joint limit
  } else if (cycle % 7 == 6) {
    input.gyro.x() = std::numeric_limits<double>::infinity();
  }
}
void fallingOver(long cycle, kickdyn::SensorInput<double>& input) {
  if (cycle > 120) {
    input.gyro << 3.0, 0.0, 0.0;  // the torso tips over at 3 rad/s
  }
}
}  // namespace

TEST_CASE("kick engine: bad sensor input is rejected and never yields NaN commands", "[engine]") {
  KickEngine<double> engine(configFor<double>(BalancerKind::Preview, KickFoot::Right));
  REQUIRE(engine.start(requestFor<double>(KickFoot::Right, kDefaultBall[0], kDefaultBall[1], 0.0)) == Status::Ok);
  kickdyn::KickRunLog<double> log;
  const auto summary = kickdyn::runKick(engine, 11U, &log, &nanEverySeventhCycle);
  CHECK(summary.sensor_rejections > 0);
  CHECK(summary.status == Status::Ok);
  for (const auto& row : log.rows) {
    for (const double value : row) {
      REQUIRE(std::isfinite(value));
    }
  }
  // Wrong size: refused before anything happens.
  kickdyn::SensorInput<double> input = engine.makeSensorInput();
  input.joint_angles.resize(3);
  kickdyn::JointCommands<double> commands = engine.makeCommands();
  CHECK(engine.update(input, commands) == Status::SensorRejected);
  CHECK(commands.angles.allFinite());
}

TEST_CASE("kick engine: losing balance aborts to the safe stance", "[engine]") {
  for (const BalancerKind balancer : {BalancerKind::Preview, BalancerKind::Lqr}) {
    KickEngine<double> engine(configFor<double>(balancer, KickFoot::Right));
    REQUIRE(engine.start(requestFor<double>(KickFoot::Right, kDefaultBall[0], kDefaultBall[1], 0.0)) == Status::Ok);
    kickdyn::KickRunLog<double> log;
    const auto summary = kickdyn::runKick(engine, 5U, &log, &fallingOver);
    // Foot first: the lifted kick foot never goes below the floor on the way to the stance (columns 17-19: true foot).
    for (const auto& row : log.rows) {
      CHECK(row[18] > -0.002);
    }
    CHECK(summary.aborted);
    CHECK(summary.status == Status::BalanceLost);
    CHECK(engine.phase() == kickdyn::KickPhase::Abort);
    // The last command is the stance (the abort blend has finished).
    const auto& last = log.rows.back();
    const std::size_t first_command = last.size() - static_cast<std::size_t>(engine.stance().size());
    for (Eigen::Index i = 0; i < engine.stance().size(); ++i) {
      CHECK(last[first_command + static_cast<std::size_t>(i)] == Approx(engine.stance()(i)).margin(1e-9));
    }
  }
}

TEST_CASE("kick engine: an unreachable demand aborts with Unreachable", "[engine]") {
  auto config = configFor<double>(BalancerKind::Preview, KickFoot::Right);
  config.target_zmp << 0.5, 0.0;  // a ZMP half a metre ahead: the COM IK cannot follow
  config.abort_margin = 10.0;     // keep the ZMP check from firing first
  KickEngine<double> engine(config);
  // Either start()'s reach check already sees that the kick leg cannot follow from the torso pose this demand needs,
  // or the run aborts.
  const Status started = engine.start(requestFor<double>(KickFoot::Right, kDefaultBall[0], kDefaultBall[1], 0.0));
  if (started != Status::Ok) {
    CHECK(cleanRefusal(started));
    CHECK(engine.phase() == kickdyn::KickPhase::Idle);
    return;
  }
  const auto summary = kickdyn::runKick(engine, 5U);
  CHECK(summary.aborted);
  CHECK((summary.status == Status::Unreachable || summary.status == Status::BalanceLost));
}

TEST_CASE("kick engine: configuration is checked", "[engine]") {
  auto config = configFor<double>(BalancerKind::Preview, KickFoot::Right);
  config.shift_duration = -1.0;
  CHECK_THROWS_AS(KickEngine<double>(config), std::invalid_argument);
  config = configFor<double>(BalancerKind::Preview, KickFoot::Right);
  KickEngine<double> engine(config);
  CHECK(engine.start(requestFor<double>(KickFoot::Left, kDefaultBall[0], kDefaultBall[1], 0.0)) == Status::InvalidInput);
}

TEMPLATE_TEST_CASE("ball model: distance, ball speed and foot speed are consistent", "[engine]", float, double) {
  using Scalar = TestType;
  kickdyn::BallModel<Scalar> model;
  // Independent: a ball leaving at v with constant deceleration a stops after v²/(2a) (kinematics).
  const Scalar v = model.ballSpeedFromDistance(Scalar(2.4));
  CHECK(double(v) == Approx(std::sqrt(2.0 * 0.3 * 2.4)).epsilon(1e-6));
  // Impact: momentum m_f·u = m_f·u' + m_b·v_b and restitution v_b − u' = e·u.
  const Scalar u = model.footSpeedFromBallSpeed(v);
  const double mf = double(model.foot_effective_mass), mb = double(model.ball_mass), e = double(model.restitution);
  const double u_after = double(u) - mb * double(v) / mf;
  CHECK(double(v) - u_after == Approx(e * double(u)).epsilon(1e-5));
  kickdyn::KickStrength<Scalar> strength;
  strength.value = Scalar(2.4);
  Scalar foot = 0;
  REQUIRE(kickdyn::footSpeedForStrength(model, strength, foot) == Status::Ok);
  CHECK(double(foot) == Approx(double(u)).epsilon(1e-6));
  strength.value = Scalar(-1);
  CHECK(kickdyn::footSpeedForStrength(model, strength, foot) == Status::NonPositiveSpeed);
  strength.value = std::numeric_limits<Scalar>::quiet_NaN();
  CHECK(kickdyn::footSpeedForStrength(model, strength, foot) == Status::InvalidInput);
}

TEMPLATE_TEST_CASE("support polygon: hull and signed distance of a square", "[engine]", float, double) {
  using Vector2 = Eigen::Matrix<TestType, 2, 1>;
  const std::array<Vector2, 5> points = {Vector2(0, 0), Vector2(1, 0), Vector2(1, 1), Vector2(0, 1),
                                         Vector2(TestType(0.5), TestType(0.5))};
  const auto square = kickdyn::SupportPolygon<TestType>::convexHull(points);
  CHECK(square.size() == 4);
  CHECK(double(square.signedDistance(Vector2(TestType(0.5), TestType(0.4)))) == Approx(0.4));
  CHECK(double(square.signedDistance(Vector2(TestType(1.5), TestType(0.5)))) == Approx(-0.5));
}
