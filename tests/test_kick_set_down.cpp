// The kick engine's set-down (KickEngineConfig::set_down_height/_duration/_hold, kickdyn's extension of the paper's
// end pose r5, Wenk & Röfer 2014 Sect. 2): the kick foot's demand, read from the engine's per-cycle telemetry on the
// built-in plant, comes straight down onto the rest pose (x, y those of r5), never rises, arrives at rest (finite
// differences of the telemetry), is held there for set_down_hold with the ZMP still in the support sole, and the
// Kick phase (phaseAt(), kickDuration(), the ZMP plan) includes all of it; with the set-down 0 the Kick phase is the
// paper's curve alone. Names live in their own namespace: this file is part of test_engine's unity translation unit.
#include <catch2/catch.hpp>

#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/kick_run.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace set_down_tests {

using Engine = kickdyn::KickEngine<double>;
using Config = kickdyn::KickEngineConfig<double>;
using Vector3 = Eigen::Vector3d;

Config setDownConfig(kickdyn::BalancerKind balancer, kickdyn::KickFoot foot) {
  Config config;
  config.balancer = balancer;
  config.kick_foot = foot;
  return config;
}

kickdyn::KickRequest<double> straightKick(kickdyn::KickFoot foot) {
  kickdyn::KickRequest<double> request;
  request.kick_foot = foot;
  request.ball = Eigen::Vector2d(0.15, foot == kickdyn::KickFoot::Right ? -0.09 : 0.09);
  request.duration = 0.9;
  request.speed = 1.0;
  return request;
}

// Columns of runKick's log (kick_run.hpp): t, phase, ..., foot_d_x, foot_d_y, foot_d_z.
constexpr std::size_t kTime = 0;
constexpr std::size_t kPhase = 1;
constexpr std::size_t kZmpDemandX = 2;
constexpr std::size_t kFootDemandX = 13;

int phaseOf(const std::vector<double>& row) { return static_cast<int>(std::lround(row[kPhase])); }
Vector3 footDemandOf(const std::vector<double>& row) {
  return Vector3(row[kFootDemandX], row[kFootDemandX + 1], row[kFootDemandX + 2]);
}

}  // namespace set_down_tests

TEST_CASE("kick set-down: the kick foot comes straight down onto its rest pose and is held there", "[engine]") {
  using namespace set_down_tests;
  for (const auto balancer : {kickdyn::BalancerKind::Preview, kickdyn::BalancerKind::Lqr}) {
    for (const auto foot : {kickdyn::KickFoot::Right, kickdyn::KickFoot::Left}) {
      const Config config = setDownConfig(balancer, foot);
      Engine engine(config);
      REQUIRE(engine.start(straightKick(foot)) == kickdyn::Status::Ok);
      const double dt = engine.cycleTime();
      const double height = config.set_down_height;
      const double descent = config.set_down_duration;
      const double hold = config.set_down_hold;
      REQUIRE(height > 0.0);
      REQUIRE(descent > 0.0);
      REQUIRE(hold > 0.0);
      // The rest pose: r5 of the geometry as given (the paper's end pose), mirrored for the foot.
      const Vector3 rest = config.geometry.forFoot(foot).end;
      const double curve = engine.trajectory().duration();
      const double ts = engine.shiftDuration();

      // The timing, against the configuration.
      CHECK(engine.kickDuration() == Approx(curve + descent + hold).margin(1e-12));
      CHECK(engine.setDownStart() == Approx(ts + curve).margin(1e-12));
      CHECK(engine.phaseAt(ts + curve + descent + hold - 1e-6) == kickdyn::KickPhase::Kick);
      CHECK(engine.phaseAt(ts + curve + descent + hold + 1e-6) == kickdyn::KickPhase::ReturnZmp);
      CHECK(engine.totalDuration() ==
            Approx(ts + curve + descent + hold + config.return_duration + config.settle_duration).margin(1e-12));
      // The curve ends straight above the rest pose, height higher (start() raised r5).
      Vector3 end, velocity, acceleration;
      engine.trajectory().evaluate(curve, end, velocity, acceleration);
      CHECK((end - (rest + height * Vector3::UnitZ())).norm() < 1e-9);

      kickdyn::KickRunLog<double> log;
      const kickdyn::KickRunSummary<double> summary = kickdyn::runKick(engine, 11U, &log);
      CAPTURE(static_cast<int>(balancer), static_cast<int>(foot), summary.status);
      REQUIRE_FALSE(summary.aborted);
      // The ZMP demand of the last cycle of the curve: it must stay there through the descent and the hold.
      double held_zmp_x = 0.0;
      double previous_z = rest.z() + height + 1e-12;
      int descent_cycles = 0;
      int hold_cycles = 0;
      double first_return = -1.0;
      std::vector<Vector3> descending;
      for (const auto& row : log.rows) {
        const double t = row[kTime];
        const Vector3 demand = footDemandOf(row);
        if (t < ts + curve - 1e-9) {
          held_zmp_x = row[kZmpDemandX];
          continue;
        }
        if (phaseOf(row) == static_cast<int>(kickdyn::KickPhase::Kick)) {
          CAPTURE(t);
          // Vertical above the rest pose, never rising, never below it.
          CHECK(std::abs(demand.x() - rest.x()) < 1e-6);
          CHECK(std::abs(demand.y() - rest.y()) < 1e-6);
          CHECK(demand.z() <= previous_z);
          CHECK(demand.z() >= rest.z() - 1e-12);
          CHECK(row[kZmpDemandX] == Approx(held_zmp_x).margin(1e-12));
          previous_z = demand.z();
          if (t < ts + curve + descent - 1e-9) {
            ++descent_cycles;
            descending.push_back(demand);
          } else {
            CHECK((demand - rest).norm() < 1e-12);  // at rest
            ++hold_cycles;
          }
        } else if (first_return < 0.0) {
          first_return = t;
          CHECK(phaseOf(row) == static_cast<int>(kickdyn::KickPhase::ReturnZmp));
        }
      }
      // The cycles of the descent and the hold, as configured (±1 for where the cycle grid falls).
      CHECK(std::abs(descent_cycles - descent / dt) <= 1.0);
      CHECK(std::abs(hold_cycles - hold / dt) <= 1.0);
      CHECK(first_return == Approx(ts + curve + descent + hold).margin(dt + 1e-9));
      // Comes down the whole height, and arrives at rest: the finite-difference speed falls towards 0 over the
      // descent's last cycles (the quintic's speed 30 h/D s²(1 − s)², averaged over the last cycle before s = 0.95 or
      // later: below 0.08 of its peak) ...
      REQUIRE(descending.size() >= 4);
      CHECK(descending.front().z() - rest.z() > 0.9 * height);
      const std::size_t last = descending.size() - 1;
      const double final_speed = (descending[last] - descending[last - 1]).norm() / dt;
      const double peak_speed = 1.875 * height / descent;  // the quintic's closed-form peak
      double fastest = 0.0;
      for (std::size_t i = 1; i < descending.size(); ++i) {
        fastest = std::max(fastest, (descending[i] - descending[i - 1]).norm() / dt);
      }
      CHECK(fastest <= peak_speed + 1e-9);
      CHECK(fastest > 0.9 * peak_speed);
      CHECK(final_speed < 0.1 * peak_speed);
      // ... and from the descent's last sample to the rest pose, in less than a cycle, only the quintic's tail.
      CHECK(descending.back().z() - rest.z() < 0.01 * height);
    }
  }
}

TEST_CASE("kick set-down: set-down 0 is the paper's end pose and timing", "[engine]") {
  using namespace set_down_tests;
  // The paper's timing (no re-timing for the joints' speeds), so that the curve's duration is the request's T.
  Config paper = setDownConfig(kickdyn::BalancerKind::Preview, kickdyn::KickFoot::Right);
  paper.joint_rate_scale = 100.0;
  paper.usePaperEndPose();
  Config extended = paper;
  const Config defaults;
  extended.set_down_height = defaults.set_down_height;
  extended.set_down_duration = defaults.set_down_duration;
  extended.set_down_hold = defaults.set_down_hold;
  const double set_down = defaults.set_down_duration + defaults.set_down_hold;
  REQUIRE(set_down > 0.0);
  Engine without(paper);
  Engine with(extended);
  const auto request = straightKick(kickdyn::KickFoot::Right);
  REQUIRE(without.start(request) == kickdyn::Status::Ok);
  REQUIRE(with.start(request) == kickdyn::Status::Ok);
  CHECK(without.kickDuration() == Approx(0.9).margin(1e-12));  // the request's T
  CHECK(without.kickDuration() == without.trajectory().duration());
  CHECK(with.trajectory().duration() == Approx(0.9).margin(1e-12));
  CHECK(with.kickDuration() == Approx(0.9 + set_down).margin(1e-12));
  CHECK(without.phaseAt(1.0 + 0.9 - 1e-6) == kickdyn::KickPhase::Kick);
  CHECK(without.phaseAt(1.0 + 0.9 + 1e-6) == kickdyn::KickPhase::ReturnZmp);
  // The paper's curve ends at r5 itself.
  Vector3 curve_end, velocity, acceleration;
  without.trajectory().evaluate(0.9, curve_end, velocity, acceleration);
  CHECK((curve_end - paper.geometry.forFoot(kickdyn::KickFoot::Right).end).norm() < 1e-12);
  // The ZMP plan: the return starts when the Kick phase ends, set-down or not.
  const auto cycle = [&](double t) { return static_cast<Eigen::Index>(std::lround(t / without.cycleTime())); };
  const double end = 1.0 + 0.9 + set_down;
  CHECK((without.demandedZmp(cycle(1.0 + 0.9)) - with.demandedZmp(cycle(end))).norm() < 1e-12);
  CHECK((without.demandedZmp(cycle(1.0 + 0.9 + 0.5)) - with.demandedZmp(cycle(end + 0.5))).norm() < 1e-12);
  CHECK((with.demandedZmp(cycle(1.0 + 0.9)) - with.demandedZmp(cycle(end))).norm() < 1e-12);  // held
  CHECK((without.demandedZmp(cycle(end)) - with.demandedZmp(cycle(end))).norm() > 1e-3);
}

TEST_CASE("kick set-down: bad set-down parameters are refused", "[engine]") {
  using namespace set_down_tests;
  Config config;
  config.set_down_height = -0.001;
  CHECK_THROWS_AS(Engine(config), std::invalid_argument);
  config = Config();
  config.set_down_duration = 0.0;  // a height with no time to come down
  CHECK_THROWS_AS(Engine(config), std::invalid_argument);
  config = Config();
  config.set_down_hold = -0.1;
  CHECK_THROWS_AS(Engine(config), std::invalid_argument);
  config = Config();
  config.usePaperEndPose();
  config.set_down_hold = 0.2;  // a hold alone is allowed
  CHECK_NOTHROW(Engine(config));
}
