// nao_kick: one complete NAO kick by the kick engine on the built-in plant (commanded angles reach the joints after
// the command delay, seeded sensor noise, gyro from the kinematics).
//
//   nao_kick [--balancer lqr|preview] [--foot left|right] [--ball X,Y] [--direction DEG] [--duration S]
//            [--speed MPS] [--robot nao-v5|nao-v6] [--out DIR]
//
// Writes DIR/nao_kick.csv (time series of demanded / estimated / true ZMP, COM, kick-foot position, joint commands)
// and, when gnuplot is installed, DIR/zmp_tracking.png (the paper's Fig. 4 for the chosen balancer) and
// DIR/kick_foot_path.png. Ends with one JSON line on stdout: status, balancer, cycles, duration_s, max_zmp_error_m,
// min_support_margin_m, ball_contact_speed, aborted. Exit 0 when the kick ran (even if the engine aborted it: the
// JSON says so), 2 for a refused option or request. SI units, support-foot sole frame.
#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/kick_run.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using Json = nlohmann::json;

int refuse(const std::string& status, const std::string& message) {
  std::cerr << "nao_kick: " << message << '\n';
  std::cout << Json{{"status", status}, {"message", message}}.dump() << '\n';
  return 2;
}

bool parsePair(const std::string& text, double& x, double& y) {
  std::istringstream in(text);
  char comma = 0;
  in >> x >> comma >> y;
  return in && comma == ',' && (in >> std::ws).eof();
}

bool gnuplotAvailable() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

void plot(const std::string& dir, const std::string& balancer) {
  const std::string script = dir + "/plots.gp";
  std::ofstream gp(script);
  gp << "set datafile separator ','\nset terminal pngcairo size 900,600\n"
     << "set output '" << dir << "/zmp_tracking.png'\nset multiplot layout 2,1 title 'ZMP tracking (" << balancer
     << " balancer)'\nset xlabel 't [s]'\nset ylabel 'x [m]'\n"
     << "plot '" << dir << "/nao_kick.csv' using 1:3 with lines title 'demanded', '' using 1:5 with lines title "
     << "'estimated', '' using 1:7 with lines title 'true'\nset ylabel 'y [m]'\n"
     << "plot '" << dir << "/nao_kick.csv' using 1:4 with lines title 'demanded', '' using 1:6 with lines title "
     << "'estimated', '' using 1:8 with lines title 'true'\nunset multiplot\n"
     << "set output '" << dir << "/kick_foot_path.png'\nset size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
     << "plot '" << dir << "/nao_kick.csv' using 14:15 with lines title 'demanded kick foot', '' using 17:18 with "
     << "lines title 'true kick foot'\n";
  gp.close();
  const std::string command = "gnuplot '" + script + "' > /dev/null 2>&1";
  if (std::system(command.c_str()) != 0) {
    std::cerr << "nao_kick: gnuplot failed, no plots written\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nao_kick: one NAO kick by the kickdyn engine on the built-in plant"};
  std::string balancer = "preview";
  std::string foot = "right";
  std::string ball = "0.15,-0.1";
  double direction = 0.0;
  double duration = 0.9;
  double speed = 1.0;
  std::string robot = "nao-v5";
  std::string out = "out/nao_kick";
  app.add_option("--balancer", balancer, "lqr or preview")->check(CLI::IsMember({"lqr", "preview"}));
  app.add_option("--foot", foot, "kick foot: left or right")->check(CLI::IsMember({"left", "right"}));
  app.add_option("--ball", ball, "ball position X,Y [m] in the support sole (right foot; y mirrored for the left)");
  app.add_option("--direction", direction, "kick direction [deg] from x towards y (mirrored for the left foot)");
  app.add_option("--duration", duration, "kick-foot motion time T [s]");
  app.add_option("--speed", speed, "foot speed v at the ball [m/s]");
  app.add_option("--robot", robot, "nao-v5 or nao-v6")->check(CLI::IsMember({"nao-v5", "nao-v6"}));
  app.add_option("--out", out, "output directory");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  double bx = 0.0;
  double by = 0.0;
  if (!parsePair(ball, bx, by)) {
    return refuse("invalid_input", "--ball must be X,Y, got '" + ball + "'");
  }
  kickdyn::KickEngineConfig<double> config;
  config.version = robot == "nao-v6" ? kickdyn::nao::Version::V6 : kickdyn::nao::Version::V5;
  config.balancer = balancer == "lqr" ? kickdyn::BalancerKind::Lqr : kickdyn::BalancerKind::Preview;
  config.kick_foot = foot == "left" ? kickdyn::KickFoot::Left : kickdyn::KickFoot::Right;
  kickdyn::KickRequest<double> request;
  const double mirror = foot == "left" ? -1.0 : 1.0;
  request.ball = Eigen::Vector2d(bx, mirror * by);
  request.direction = kickdyn::KickRequest<double>::directionFromDegrees(mirror * direction);
  request.duration = duration;
  request.speed = speed;
  request.kick_foot = config.kick_foot;

  kickdyn::KickRunLog<double> log;
  kickdyn::KickRunSummary<double> summary;
  try {
    kickdyn::KickEngine<double> engine(config);
    const kickdyn::Status started = engine.start(request);
    if (started != kickdyn::Status::Ok) {
      return refuse(std::string(kickdyn::statusName(started)), engine.trajectory().message());
    }
    summary = kickdyn::runKick(engine, 42U, &log);
  } catch (const std::invalid_argument& e) {
    return refuse("invalid_input", e.what());
  }

  std::error_code error;
  std::filesystem::create_directories(out, error);
  std::ofstream csv(out + "/nao_kick.csv");
  if (!csv) {
    return refuse("io_error", "cannot write " + out + "/nao_kick.csv");
  }
  csv.precision(9);
  csv << log.header << '\n';
  for (const auto& row : log.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      csv << (i ? "," : "") << row[i];
    }
    csv << '\n';
  }
  csv.close();
  if (gnuplotAvailable()) {
    plot(out, balancer);
  }
  Json result{{"status", std::string(kickdyn::statusName(summary.status))},
              {"balancer", balancer},
              {"cycles", summary.cycles},
              {"duration_s", summary.duration},
              {"max_zmp_error_m", summary.max_zmp_error},
              {"min_support_margin_m", summary.min_support_margin},
              {"ball_contact_speed", summary.ball_contact_speed},
              {"aborted", summary.aborted}};
  std::cout << result.dump() << '\n';
  return 0;
}
