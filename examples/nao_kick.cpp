// nao_kick: one complete NAO kick by the kick engine on the built-in plant (commanded angles reach the joints after
// the command delay, seeded sensor noise, gyro from the kinematics).
//
//   nao_kick [--balancer lqr|preview] [--foot left|right] [--ball X,Y] [--direction DEG] [--duration S]
//            [--speed MPS] [--robot nao-v5|nao-v6] [--foot-contour sole|bhuman2013] [--out DIR]
//
// --foot-contour: the kick foot's contact contour (KickGeometry::foot_contour): the sole outline's front (the
// default, nao::rightSoleFrontContour()) or B-Human's 2013 measured front edge (the paper's,
// nao::rightFootFrontContour()).
// Writes DIR/nao_kick.csv (time series of demanded / estimated / true / cart-table ZMP, COM, kick-foot position,
// joint commands) and DIR/nao_kick_<other balancer>.csv (the same request with the other balancer, for Fig. 4);
// when gnuplot is installed also DIR/zmp_tracking.png (x and y, chosen balancer), DIR/fig4_zmp_tracking_y.png (the
// paper's Fig. 4: LQR left, preview right with the cart-table model's ZMP dashed) and DIR/kick_foot_path.png.
// Ends with one JSON line on stdout: status, balancer, cycles, duration_s, max_zmp_error_m, min_support_margin_m,
// ball_contact_speed, aborted, and the timing start() planned: requested_speed_mps (--speed, after the steep
// profile's cap), planned_speed_mps (the v the curve was built for, lower where the joints at the ball need it),
// kick_duration_s (the Kick phase, >= --duration) and joint_rates_within_limits (false when the re-timing ran out of
// attempts with the predicted rates above joint_rate_scale of the limits). Exit 0 when the kick ran (even if the
// engine aborted it: the JSON says so), 2 for a refused option or request. SI units, support-foot sole frame. On
// stderr, one line on the timing start() chose: the Kick phase as kicked (start() may stretch the request's T to
// keep the joints within their speeds), the curve's speed at the ball (lowered below --speed only where the joints
// at the ball need it) and the run's largest commanded joint rate as a fraction of the joints' velocity limits.

#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/kick_run.hpp"
#include "cli_util.hpp"
#include "kick_command_line.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using kickdyn_examples::gnuplotAvailable;
using kickdyn_examples::KickCommandLine;

using Json = nlohmann::json;

int refuse(const std::string& status, const std::string& message) {
  std::cerr << "nao_kick: " << message << '\n';
  return kickdyn_examples::printRefusal(status, message);
}

bool writeCsv(const std::string& path, const kickdyn::KickRunLog<double>& log) {
  std::ofstream csv(path);
  if (!csv) {
    return false;
  }
  csv.precision(9);
  csv << log.header << '\n';
  for (const auto& row : log.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      csv << (i ? "," : "") << row[i];
    }
    csv << '\n';
  }
  return static_cast<bool>(csv);
}

// Columns of the CSV (kick_run.hpp): 1 t, 3/4 demanded ZMP, 5/6 estimated ZMP, 7/8 true ZMP, 14-16 demanded kick
// foot, 17-19 true kick foot, 21/22 cart-table model ZMP.
void plot(const std::string& dir, const std::string& balancer, const std::string& lqr_csv,
          const std::string& preview_csv) {
  const std::string script = dir + "/plots.gp";
  const std::string csv = dir + "/nao_kick.csv";
  std::ofstream gp(script);
  gp << "set datafile separator ','\nset key autotitle columnhead\nset terminal pngcairo size 900,600\n"
     << "set output '" << dir << "/zmp_tracking.png'\nset multiplot layout 2,1 title 'ZMP tracking (" << balancer
     << " balancer)'\nset xlabel 't [s]'\nset ylabel 'x [m]'\n"
     << "plot '" << csv << "' using 1:3 with lines title 'demanded', '' using 1:5 with lines title "
     << "'estimated', '' using 1:7 with lines title 'true (plant)'\nset ylabel 'y [m]'\n"
     << "plot '" << csv << "' using 1:4 with lines title 'demanded', '' using 1:6 with lines title "
     << "'estimated', '' using 1:8 with lines title 'true (plant)'\nunset multiplot\n"
     // The paper's Fig. 4: ZMP tracking in y, LQR left, cart-table (preview) right with the model's ZMP dashed
     // (noenhanced: gnuplot would read the '&' as markup).
     << "set terminal pngcairo size 1200,450\nset output '" << dir << "/fig4_zmp_tracking_y.png'\n"
     << "set multiplot layout 1,2 title 'ZMP tracking in y (Wenk & Roefer 2014, Fig. 4)' noenhanced\n"
     << "set xlabel 't [s]'\nset ylabel 'y [m]'\nset title 'LQR'\n"
     << "plot '" << lqr_csv << "' using 1:4 with lines lw 2 title 'demanded', '' using 1:6 with lines title "
     << "'estimated (inverse dynamics)'\nset title 'cart-table preview'\n"
     << "plot '" << preview_csv << "' using 1:4 with lines lw 2 title 'demanded', '' using 1:6 with lines title "
     << "'estimated (inverse dynamics)', '' using 1:22 with lines dt 2 title 'cart-table model'\nunset multiplot\n"
     << "unset title\nset terminal pngcairo size 900,600\n"
     << "set output '" << dir << "/kick_foot_path.png'\nset size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
     << "plot '" << csv << "' using 14:15 with lines title 'demanded kick foot', '' using 17:18 with "
     << "lines title 'true kick foot'\n";
  gp.close();
  kickdyn_examples::runGnuplot(script, "nao_kick");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nao_kick: one NAO kick by the kickdyn engine on the built-in plant"};
  KickCommandLine options("out/nao_kick");
  options.addTo(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  kickdyn::KickEngineConfig<double> config;
  kickdyn::KickRequest<double> request;
  std::string bad_option;
  if (!options.apply(config, request, bad_option)) {
    return refuse("invalid_input", bad_option);
  }
  const std::string& balancer = options.balancer;
  const std::string& out = options.out;

  // The chosen balancer's run gives the JSON; the other balancer's run of the same request is only for Fig. 4.
  kickdyn::KickRunLog<double> log;
  kickdyn::KickRunLog<double> other_log;
  kickdyn::KickRunSummary<double> summary;
  double requested_speed = 0;
  double planned_speed = 0;
  bool rates_within_limits = false;
  try {
    kickdyn::KickEngine<double> engine(config);
    const kickdyn::Status started = engine.start(request);
    if (started != kickdyn::Status::Ok) {
      std::string message = engine.trajectory().message();
      if (started == kickdyn::Status::Unreachable && engine.reachFailureJoint() != nullptr) {
        message = std::string("the kick leg cannot follow the trajectory: ") + engine.reachFailureJoint() +
                  " at its limit at t = " + std::to_string(engine.reachFailureTime()) + " s of the kick";
      } else if (started == kickdyn::Status::BallOverlapsFoot) {
        const double clearance_mm = engine.ballClearance() * 1000.0;
        std::ostringstream text;
        text.precision(1);
        text << std::fixed << "the ball's disc "
             << (clearance_mm < 0.0 ? "overlaps a resting foot's sole by " : "is only ")
             << std::abs(clearance_mm) << (clearance_mm < 0.0 ? " mm" : " mm from a resting foot's sole")
             << " (" << engine.config().ball_foot_clearance * 1000.0 << " mm clearance needed)";
        message = text.str();
      }
      return refuse(std::string(kickdyn::statusName(started)), message);
    }
    requested_speed = engine.requestedSpeed();
    planned_speed = engine.plannedSpeed();
    rates_within_limits = engine.jointRatesWithinLimits();
    summary = kickdyn::runKick(engine, 42U, &log);
    std::cerr << "nao_kick: kick phase " << summary.kick_duration << " s (T " << request.duration
              << " s requested), contact speed " << summary.demanded_contact_speed << " m/s"
              << (engine.speedCappedByJointRates() ? " (lowered for the joint rates)" : "")
              << ", peak joint rate " << summary.max_command_rate_ratio << " v_max ("
              << engine.model().coordinateName(summary.max_command_rate_coordinate) << ")\n";
    kickdyn::KickEngineConfig<double> other_config = config;
    other_config.balancer =
        balancer == "lqr" ? kickdyn::BalancerKind::Preview : kickdyn::BalancerKind::Lqr;
    kickdyn::KickEngine<double> other(other_config);
    if (other.start(request) == kickdyn::Status::Ok) {
      static_cast<void>(kickdyn::runKick(other, 42U, &other_log));
    }
  } catch (const std::invalid_argument& e) {
    return refuse("invalid_input", e.what());
  }

  std::error_code error;
  std::filesystem::create_directories(out, error);
  const std::string other_name = balancer == "lqr" ? "preview" : "lqr";
  const std::string csv = out + "/nao_kick.csv";
  const std::string other_csv = out + "/nao_kick_" + other_name + ".csv";
  if (!writeCsv(csv, log) || !writeCsv(other_csv, other_log)) {
    return refuse("io_error", "cannot write the CSV files into " + out);
  }
  if (gnuplotAvailable()) {
    plot(out, balancer, balancer == "lqr" ? csv : other_csv, balancer == "lqr" ? other_csv : csv);
  }
  Json result{{"status", std::string(kickdyn::statusName(summary.status))},
              {"balancer", balancer},
              {"cycles", summary.cycles},
              {"duration_s", summary.duration},
              {"max_zmp_error_m", summary.max_zmp_error},
              {"min_support_margin_m", summary.min_support_margin},
              {"ball_contact_speed", summary.ball_contact_speed},
              {"aborted", summary.aborted},
              {"requested_speed_mps", requested_speed},
              {"planned_speed_mps", planned_speed},
              {"kick_duration_s", summary.kick_duration},
              {"joint_rates_within_limits", rates_within_limits}};
  std::cout << result.dump() << '\n';
  return 0;
}
