// The simulation issue's matrix of kicks and robustness runs (label "sim"): both feet, both balancers, 0°, 25°, 50°
// and 80° at the balls where the engine accepts each direction, closed loop in MuJoCo with the engine's and the
// scene's defaults. Every kick must stand and move the ball at least 0.3 m; the ball's direction error is reported
// per demanded direction as mean and σ, the way Wenk & Röfer 2014 Fig. 5 does, together with the COP margin and the
// RMS of the engine's inverse-dynamics ZMP against MuJoCo's centre of pressure. Each case writes its rows to
// sim_report_<case>.md in the working directory (.ci/run prints them) and to stdout. The same kicks as
// tools/sim_matrix.sh (which takes extra nao_kick_sim options, for experiments); docs/simulation.md has the table.
#include <catch2/catch.hpp>

#include "kickdyn/sim/kick_simulation.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using Ball = std::array<double, 2>;  // [m] in the support sole, for the right kick foot (y mirrored for the left)

struct KickSetting {
  kickdyn::BalancerKind balancer = kickdyn::BalancerKind::Preview;
  kickdyn::KickFoot foot = kickdyn::KickFoot::Right;
  double direction_deg = 0.0;  ///< for the right foot (mirrored for the left)
  Ball ball{0.15, -0.09};
};

double mirrorOf(kickdyn::KickFoot foot) { return foot == kickdyn::KickFoot::Left ? -1.0 : 1.0; }

kickdyn::sim::KickSimulationConfig configFor(const KickSetting& kick) {
  kickdyn::sim::KickSimulationConfig config;
  const double mirror = mirrorOf(kick.foot);
  config.engine.balancer = kick.balancer;
  config.engine.kick_foot = config.request.kick_foot = kick.foot;
  config.request.ball = Eigen::Vector2d(kick.ball[0], mirror * kick.ball[1]);
  config.request.direction = kickdyn::KickRequest<double>::directionFromDegrees(mirror * kick.direction_deg);
  return config;
}

const char* nameOf(kickdyn::BalancerKind balancer) {
  return balancer == kickdyn::BalancerKind::Lqr ? "lqr" : "preview";
}

const char* nameOf(kickdyn::KickFoot foot) { return foot == kickdyn::KickFoot::Left ? "left" : "right"; }

/// value with `digits` decimals (and its sign, if `sign`).
std::string fixed(double value, int digits, bool sign = false) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << (sign ? std::showpos : std::noshowpos) << value;
  return text.str();
}

/// The rows of one case, written to sim_report_<name>.md and stdout when the case ends.
class Report {
 public:
  explicit Report(std::string name) : name_(std::move(name)) {}
  Report(const Report&) = delete;
  Report& operator=(const Report&) = delete;
  ~Report() {
    std::ofstream("sim_report_" + name_ + ".md") << text_.str();
    std::cout << text_.str() << std::flush;
  }
  std::ostringstream& out() { return text_; }

 private:
  std::string name_;
  std::ostringstream text_;
};

void writeKickHeader(Report& report) {
  report.out() << "| balancer | foot | direction [°] | ball [m] | fell | ball dir [°] | error [°] | ball [m] "
                  "| min COP margin [mm] | ZMP−COP RMS [mm] |\n|---|---|---|---|---|---|---|---|---|---|\n";
}

// The balls of each direction (right foot): where the engine starts that kick (docs/simulation.md; the 50° kick
// only for balls x 0.195–0.21 m, y −0.055 / −0.06 m, the foot's reach).
std::vector<Ball> ballsFor(int direction_deg) {
  switch (direction_deg) {
    case 0: return {{0.15, -0.09}, {0.16, -0.10}, {0.15, -0.10}};
    case 25: return {{0.15, -0.08}, {0.155, -0.08}, {0.165, -0.08}};
    case 50: return {{0.21, -0.06}, {0.20, -0.06}};
    default: return {{0.155, -0.06}, {0.16, -0.06}, {0.165, -0.0575}};
  }
}

// The kicks of one direction over both balancers and feet; returns the direction errors [deg].
std::vector<double> runDirection(int direction_deg, Report& report) {
  writeKickHeader(report);
  std::vector<double> errors;
  for (const auto balancer : {kickdyn::BalancerKind::Preview, kickdyn::BalancerKind::Lqr}) {
    for (const Ball& ball : ballsFor(direction_deg)) {
      double right_direction = 0.0;
      for (const auto foot : {kickdyn::KickFoot::Right, kickdyn::KickFoot::Left}) {
        const KickSetting kick{balancer, foot, double(direction_deg), ball};
        const kickdyn::sim::KickSimulationResult result = kickdyn::sim::simulateKick(configFor(kick));
        const double direction = mirrorOf(foot) * result.ball_direction_deg;  // as if kicked with the right foot
        const double error = direction - direction_deg;
        report.out() << "| " << nameOf(balancer) << " | " << nameOf(foot) << " | " << direction_deg << " | "
                     << "(" << fixed(ball[0], 3) << ", " << fixed(ball[1], 4) << ") | "
                     << (result.fell ? result.fall_reason : "no") << " | " << fixed(direction, 1) << " | "
                     << fixed(error, 1, true) << " | " << fixed(result.ball_distance_m, 2) << " | "
                     << fixed(1e3 * result.min_cop_margin_m, 1) << " | " << fixed(1e3 * result.zmp_vs_cop_rms_m, 1)
                     << " |\n";
        CAPTURE(nameOf(balancer), nameOf(foot), direction_deg, ball[0], ball[1], result.status, result.fall_reason,
                result.fall_time, result.ball_distance_m, direction);
        REQUIRE(result.started);
        CHECK_FALSE(result.fell);
        CHECK(result.ball_distance_m >= 0.3);
        // The engine's ZMP (inverse dynamics on its joint estimates) against the COP of MuJoCo's contact forces
        // over the whole kick; measured 12.0–14.4 mm.
        CHECK(result.zmp_vs_cop_rms_m < 0.02);
        // The scene, the robot and the engine are mirror-symmetric: the left kick sends the ball the mirrored way
        // (measured within 0.6°; the physics' order of contacts is not mirrored exactly).
        if (foot == kickdyn::KickFoot::Right) {
          right_direction = direction;
        } else {
          CHECK(std::abs(direction - right_direction) < 1.5);
        }
        errors.push_back(error);
      }
    }
  }
  return errors;
}

void checkDirection(int direction_deg, double max_mean_error_deg) {
  Report report("matrix_" + std::to_string(direction_deg) + "deg");
  const std::vector<double> errors = runDirection(direction_deg, report);
  REQUIRE(errors.size() >= 2);
  const Eigen::Map<const Eigen::VectorXd> error(errors.data(), static_cast<Eigen::Index>(errors.size()));
  const double mean = error.mean();
  const double sigma = std::sqrt((error.array() - mean).square().sum() / double(error.size() - 1));
  report.out() << "\n| direction [°] | kicks | direction error mean [°] | σ [°] |\n|---|---|---|---|\n| "
               << direction_deg << " | " << errors.size() << " | " << fixed(mean, 1, true) << " | " << fixed(sigma, 1)
               << " |\n\n";
  CAPTURE(direction_deg, mean, sigma);
  CHECK(std::abs(mean) <= max_mean_error_deg);
  CHECK(sigma < 3.0);  // [deg] measured 0.7–2.0°
}

}  // namespace

// The aim is every mean within 5°; 0°, 25° and 80° meet it (measured −3.2°, −2.2°, +2.9°).
TEST_CASE("sim matrix: 0° kicks stand, the ball goes within 5° of the demand", "[sim][matrix]") { checkDirection(0, 5.0); }

TEST_CASE("sim matrix: 25° kicks stand, the ball goes within 5° of the demand", "[sim][matrix]") {
  checkDirection(25, 5.0);
}

// 50° does not meet the aim: measured −9.7° (σ 2.0°), where Wenk & Röfer's real NAO sent a demanded 50° to 32°
// (−18°). What loses it (the support sole's turn on the floor, the kick foot's yaw and lag at the ball, the
// polygonal toe) is in docs/simulation.md; the bound guards what is reached.
TEST_CASE("sim matrix: 50° kicks stand, the ball within 12° of the demand (the aim 5° not met)", "[sim][matrix]") {
  checkDirection(50, 12.0);
}

TEST_CASE("sim matrix: 80° kicks stand, the ball goes within 5° of the demand", "[sim][matrix]") {
  checkDirection(80, 5.0);
}

// The robustness set on the straight kick (0°, right foot, ball (0.15, −0.09)), one change at a time:
// mass ±10 %, command delay 1–4 cycles, friction 0.5–1.2, motor torque ×0.8. Every run is reported; the mass, delay
// and friction runs must stand. Torque ×0.8 is reported, not required: the kick leg's motors then cannot lift the
// sole clear in the swing (it drags on the floor, docs/simulation.md), with either balancer.
TEST_CASE("sim robustness: the straight kick under mass, delay, friction and torque changes", "[sim][robustness]") {
  struct Variation {
    std::string name;
    double mass_scale = 1.0;
    int delay_cycles = 3;
    double friction = 1.0;
    double torque_scale = 1.0;
    bool must_stand = true;
  };
  const std::vector<Variation> variations{
      {"mass ×0.9", 0.9, 3, 1.0, 1.0, true},   {"mass ×1.1", 1.1, 3, 1.0, 1.0, true},
      {"delay 1", 1.0, 1, 1.0, 1.0, true},     {"delay 2", 1.0, 2, 1.0, 1.0, true},
      {"delay 3", 1.0, 3, 1.0, 1.0, true},     {"delay 4", 1.0, 4, 1.0, 1.0, true},
      {"friction 0.5", 1.0, 3, 0.5, 1.0, true}, {"friction 0.8", 1.0, 3, 0.8, 1.0, true},
      {"friction 1.0", 1.0, 3, 1.0, 1.0, true}, {"friction 1.2", 1.0, 3, 1.2, 1.0, true},
      {"torque ×0.8", 1.0, 3, 1.0, 0.8, false}};
  Report report("robustness");
  report.out() << "| balancer | change | stands | reason | min COP margin [mm] | ball [m] | ball dir [°] |\n"
                  "|---|---|---|---|---|---|---|\n";
  for (const auto balancer : {kickdyn::BalancerKind::Preview, kickdyn::BalancerKind::Lqr}) {
    int standing = 0;
    for (const Variation& variation : variations) {
      kickdyn::sim::KickSimulationConfig config = configFor(KickSetting{balancer});
      config.scene.mass_scale = variation.mass_scale;
      config.command_delay_cycles = variation.delay_cycles;
      config.scene.friction = variation.friction;
      config.scene.torque_scale = variation.torque_scale;
      const kickdyn::sim::KickSimulationResult result = kickdyn::sim::simulateKick(config);
      standing += result.started && !result.fell ? 1 : 0;
      report.out() << "| " << nameOf(balancer) << " | " << variation.name << " | " << (result.fell ? "no" : "yes")
                   << " | " << result.fall_reason << " | " << fixed(1e3 * result.min_cop_margin_m, 1) << " | "
                   << fixed(result.ball_distance_m, 2) << " | " << fixed(result.ball_direction_deg, 1) << " |\n";
      CAPTURE(nameOf(balancer), variation.name, result.status, result.fall_reason, result.fall_time);
      REQUIRE(result.started);
      if (variation.must_stand) {
        CHECK_FALSE(result.fell);
      }
    }
    report.out() << "| " << nameOf(balancer) << " | **stand** | **" << standing << " / " << variations.size()
                 << "** | | | | |\n";
  }
  report.out() << '\n';
}
