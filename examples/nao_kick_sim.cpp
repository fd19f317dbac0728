// nao_kick_sim: one NAO kick in MuJoCo, closed loop (kickdyn/sim/kick_simulation.hpp): the kick engine reads the
// simulated joint angles and gyro every motion cycle, its commands reach torque-limited position servos after the
// robot's command delay, the simulator steps at 1 ms, the ball is the SPL ball (100 mm, 44 g).
//
//   nao_kick_sim [--balancer lqr|preview] [--foot left|right] [--ball X,Y] [--direction DEG] [--speed MPS]
//                [--out DIR] [--png]
//                [--duration S] [--robot nao-v5|nao-v6] [--friction MU] [--mass-scale K] [--torque-scale K]
//                [--delay CYCLES] [--gain KP] [--motor dc|effort] [--gear-efficiency ETA] [--damping B]
//                [--no-early-touchdown]
//                [--lqr-error-weight Q] [--lqr-velocity-weight Q] [--lqr-acceleration-weight Q] [--lqr-jerk-weight R]
//                [--lqr-horizon K] [--target-zmp X,Y] [--steep-target-zmp-x X] [--shift-duration S]
//                [--return-duration S] [--return-cap-fraction F] [--joint-rate-scale K] [--command-rate-scale K]
//                [--ball-front-contour] [--ball-hull-subdivisions N] [--ball-solref TIMECONST,DAMPRATIO]
//                [--set-down-height M] [--set-down-duration S] [--set-down-hold S] [--foot-contour sole|bhuman2013]
//                [--ik-kick-heading]
//
// The engine options set KickEngineConfig fields (engine_config.hpp; unset: the engine's defaults): the LQR's
// weights and horizon (lqr.*), target_zmp (for a left support sole, mirrored like --ball), steep.target_zmp_x (50°
// and 80° kicks), shift_duration, return_duration, geometry.return_cap_fraction (the kick foot's return to its start
// pose: at most this fraction of T), joint_rate_scale, command_rate_scale, set_down_height, set_down_duration,
// set_down_hold (the kick foot set down from above onto its rest pose; all three 0: the paper's end pose and
// timing), geometry.foot_contour (--foot-contour, as in nao_kick), ik_kick_heading_task (--ik-kick-heading: the COM
// IK holds the kick sole's heading, the torso's yaw left free; docs/simulation.md). The scene options:
// KickSimulationConfig::ball_meets_front_contour, SceneOptions::ball_hull_subdivisions, the ball's contact softness
// SceneOptions::ball_contact_timeconst and ball_contact_dampratio (--ball-solref; MuJoCo's default 0.02,1).
//
// Writes DIR/nao_kick_sim.csv (per motion cycle: phase, torso tilt, COP, the engine's estimated and demanded ZMP,
// kick foot, ball) and, when gnuplot is installed, DIR/zmp_vs_cop.png and DIR/ball_path.png; with --png also
// DIR/ball_contact.png, MuJoCo's rendering of the moment the ball starts to roll (or of the run's end if it never
// does; stderr says so) (offscreen through EGL; a build
// without EGL, or a machine without a usable EGL device, says so on stderr and goes on). Ends with
// one JSON line on stdout: status, fell, max_tilt_deg, min_cop_margin_m, zmp_vs_cop_rms_m, ball_distance_m,
// ball_direction_deg, ball_speed_mps (then the extras: fall_reason, fall_time_s, touchdown_s and
// touchdown_demand_height_m (the kick sole's first floor contact after the ball, −1 if none, and the height its
// demand still had then), balancer, foot, cycles). Exit 0
// when the kick ran (also if the robot fell: the JSON says so), 2 for a refused option or request. SI units; the
// world is the support sole's start frame; the ball and direction are given for the right foot and mirrored (y,
// angle) for the left, as nao_kick does.
#include "kickdyn/sim/kick_simulation.hpp"
#include "cli_util.hpp"
#include "kick_command_line.hpp"
#ifdef KICKDYN_NAO_KICK_SIM_RENDER
#include "sim_frame_render.hpp"
#endif

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace {

using Json = nlohmann::ordered_json;  // the fields in the documented order

int refuse(const std::string& status, const std::string& message) {
  std::cerr << "nao_kick_sim: " << message << '\n';
  return kickdyn_examples::printRefusal(status, message);
}

bool writeCsv(const std::string& path, const kickdyn::sim::KickSimulationResult& result) {
  std::ofstream csv(path);
  if (!csv) {
    return false;
  }
  csv.precision(9);
  csv << "t,phase,tilt_deg,cop_valid,cop_x,cop_y,cop_margin,zmp_est_x,zmp_est_y,zmp_d_x,zmp_d_y,foot_x,foot_y,"
         "foot_z,ball_x,ball_y,floor_force\n";
  for (const auto& s : result.samples) {
    csv << s.time << ',' << kickdyn::kickPhaseName(s.phase) << ',' << s.tilt_deg << ',' << int(s.cop_valid) << ','
        << s.cop.x() << ',' << s.cop.y() << ',' << s.cop_margin << ',' << s.estimated_zmp.x() << ','
        << s.estimated_zmp.y() << ',' << s.demanded_zmp.x() << ',' << s.demanded_zmp.y() << ',' << s.kick_foot.x()
        << ',' << s.kick_foot.y() << ',' << s.kick_foot.z() << ',' << s.ball.x() << ',' << s.ball.y() << ','
        << s.floor_force << '\n';
  }
  return static_cast<bool>(csv);
}

void plot(const std::string& dir) {
  const std::string script = dir + "/plots_sim.gp";
  const std::string csv = dir + "/nao_kick_sim.csv";
  std::ofstream gp(script);
  gp << "set datafile separator ','\nset terminal pngcairo size 900,600\n"
     << "set output '" << dir << "/zmp_vs_cop.png'\nset multiplot layout 2,1 title 'ZMP (engine) vs COP (MuJoCo)'\n"
     << "set xlabel 't [s]'\nset ylabel 'x [m]'\n"
     << "plot '" << csv << "' every ::1 using 1:10 with lines title 'demanded', '' every ::1 using 1:8 with lines "
     << "title 'estimated ZMP', '' every ::1 using 1:($4>0?$5:1/0) with lines title 'COP'\nset ylabel 'y [m]'\n"
     << "plot '" << csv << "' every ::1 using 1:11 with lines title 'demanded', '' every ::1 using 1:9 with lines "
     << "title 'estimated ZMP', '' every ::1 using 1:($4>0?$6:1/0) with lines title 'COP'\nunset multiplot\n"
     << "set output '" << dir << "/ball_path.png'\nset size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
     << "plot '" << csv << "' every ::1 using 15:16 with lines title 'ball', '' every ::1 using 12:13 with lines "
     << "title 'kick foot'\n";
  gp.close();
  kickdyn_examples::runGnuplot(script, "nao_kick_sim");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nao_kick_sim: one NAO kick by the kickdyn engine in MuJoCo, closed loop"};
  kickdyn_examples::KickCommandLine options("out/nao_kick_sim");
  options.addTo(app);
  bool png = false;
  kickdyn::sim::KickSimulationConfig config;
  app.add_flag("--png", png, "render a frame at ball contact (needs a MuJoCo renderer)");
  app.add_option("--friction", config.scene.friction, "floor and sole friction coefficient");
  app.add_option("--mass-scale", config.scene.mass_scale, "factor on every link's mass and inertia");
  app.add_option("--torque-scale", config.scene.torque_scale, "factor on every servo's torque limit");
  app.add_option("--delay", config.command_delay_cycles, "command delay [motion cycles]");
  app.add_option("--gain", config.scene.position_gain, "servo stiffness [N m/rad]");
  std::string motor = "dc";
  app.add_option("--motor", motor,
                 "servo torque model: dc (the NAO's DC motors: stall torque x gear efficiency, back-EMF damping) or "
                 "effort (URDF5 effort limits, no back-EMF)")
      ->check(CLI::IsMember({"dc", "effort"}));
  app.add_option("--gear-efficiency", config.scene.gear_efficiency, "gearbox efficiency of the dc motor model");
  app.add_option("--damping", config.scene.joint_damping, "joint damping besides the back-EMF [N m s/rad]");
  kickdyn::KickEngineConfig<double>& engine = config.engine;
  app.add_option("--lqr-error-weight", engine.lqr.error_weight, "LQR: Q of the ZMP error [1/m^2]");
  app.add_option("--lqr-velocity-weight", engine.lqr.velocity_weight, "LQR: Q of the pair rates [s^2/rad^2]");
  app.add_option("--lqr-acceleration-weight", engine.lqr.acceleration_weight,
                 "LQR: Q of the pair accelerations [s^4/rad^2]");
  app.add_option("--lqr-jerk-weight", engine.lqr.jerk_weight, "LQR: R of the pair jerks [s^6/rad^2]");
  app.add_option("--lqr-horizon", engine.lqr.horizon, "LQR: horizon k [cycles]");
  std::string target_zmp;
  app.add_option("--target-zmp", target_zmp, "target ZMP X,Y [m] in a left support sole (mirrored for the right)");
  app.add_option("--steep-target-zmp-x", engine.steep.target_zmp_x, "target ZMP x of the 50/80 deg kicks [m]");
  app.add_option("--shift-duration", engine.shift_duration, "ZMP shift into the support sole [s]");
  app.add_option("--return-duration", engine.return_duration, "ZMP return between the feet [s]");
  app.add_option("--return-cap-fraction", engine.geometry.return_cap_fraction,
                 "the kick foot's return to its start pose takes at most this fraction of T");
  app.add_option("--joint-rate-scale", engine.joint_rate_scale,
                 "start() slows the kick while its joint rates exceed this fraction of the limits (100: off)");
  app.add_option("--command-rate-scale", engine.command_rate_scale,
                 "no command moves a joint faster than this fraction of its velocity limit (100: off)");
  app.add_option("--set-down-height", engine.set_down_height,
                 "the kick-foot curve ends this far above the rest pose, then descends onto it [m] (0: the paper's)");
  app.add_option("--set-down-duration", engine.set_down_duration, "the set-down's vertical descent [s]");
  app.add_option("--set-down-hold", engine.set_down_hold,
                 "the kick foot held at rest, ZMP still in the support sole, before the ZMP returns [s]");
  app.add_flag("--ik-kick-heading", engine.ik_kick_heading_task,
               "the COM IK holds the kick sole's heading instead of the torso's yaw (the coupled HipYawPitch serves "
               "the kick foot)");
  app.add_flag("--ball-front-contour", config.ball_meets_front_contour,
               "the ball also meets B-Human's 2013 front contour (--foot-contour bhuman2013's), not only the sole "
               "outline");
  app.add_option("--ball-hull-subdivisions", config.scene.ball_hull_subdivisions,
                 "points per sole-outline edge of the ball's foot prism (1: the polygon)");
  std::string ball_solref;
  app.add_option("--ball-solref", ball_solref,
                 "MuJoCo solref of the ball's contacts: time constant [s], damping ratio (default 0.02,1: no bounce)");
  bool no_early_touchdown = false;
  app.add_flag("--no-early-touchdown", no_early_touchdown,
               "count a kick-sole contact in the set-down as a fall while its demand is still above 5 mm");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  config.early_touchdown = !no_early_touchdown;
  config.nao_motors = motor == "dc";
  std::string bad_option;
  if (!options.apply(config.engine, config.request, bad_option)) {
    return refuse("invalid_input", bad_option);
  }
  if (!target_zmp.empty() &&
      !kickdyn_examples::parsePair(target_zmp, config.engine.target_zmp.x(), config.engine.target_zmp.y())) {
    return refuse("invalid_input", "--target-zmp must be X,Y, got '" + target_zmp + "'");
  }
  if (!ball_solref.empty() && !kickdyn_examples::parsePair(ball_solref, config.scene.ball_contact_timeconst,
                                                           config.scene.ball_contact_dampratio)) {
    return refuse("invalid_input", "--ball-solref must be TIMECONST,DAMPRATIO, got '" + ball_solref + "'");
  }
  const std::string& balancer = options.balancer;
  const std::string& foot = options.foot;
  const std::string& out = options.out;
  const double mirror = foot == "left" ? -1.0 : 1.0;  // the result's direction, like the request's, for the right foot

  std::error_code error;
  std::filesystem::create_directories(out, error);
  std::string render_message = "this build has no MuJoCo renderer (EGL)";
#ifdef KICKDYN_NAO_KICK_SIM_RENDER
  if (png) {
    config.on_ball_contact = [&](kickdyn::sim::MujocoPlant& plant) {
      const Eigen::Vector3d ball_position = plant.ballPosition();
      render_message = kickdyn_examples::renderFrame(plant.model(), plant.data(),
                                                     {ball_position.x(), ball_position.y(), 0.15},
                                                     out + "/ball_contact.png");
    };
  }
#endif
  kickdyn::sim::KickSimulationResult result;
  try {
    result = kickdyn::sim::simulateKick(config);
  } catch (const std::invalid_argument& e) {
    return refuse("invalid_input", e.what());
  }
  if (!result.started) {
    return refuse(result.status, "the engine refused the kick request (status " + result.status + ")");
  }
  if (!writeCsv(out + "/nao_kick_sim.csv", result)) {
    return refuse("io_error", "cannot write the CSV file into " + out);
  }
  if (kickdyn_examples::gnuplotAvailable()) {
    plot(out);
  }
  if (png && !render_message.empty()) {
    std::cerr << "nao_kick_sim: --png: " << render_message << '\n';
  } else if (png && !result.ball_hit) {
    std::cerr << "nao_kick_sim: --png: the ball was never hit; ball_contact.png shows the end of the run\n";
  }
  Json json{{"status", result.status},
            {"fell", result.fell},
            {"max_tilt_deg", result.max_tilt_deg},
            {"min_cop_margin_m", result.min_cop_margin_m},
            {"zmp_vs_cop_rms_m", result.zmp_vs_cop_rms_m},
            {"ball_distance_m", result.ball_distance_m},
            {"ball_direction_deg", mirror * result.ball_direction_deg},
            {"ball_speed_mps", result.ball_speed_mps},
            {"fall_reason", result.fall_reason},
            {"fall_time_s", result.fall_time},
            {"touchdown_s", result.touchdown_time},
            {"touchdown_demand_height_m", result.touchdown_demand_height_m},
            {"balancer", balancer},
            {"foot", foot},
            {"cycles", result.cycles}};
  std::cout << json.dump() << '\n';
  return 0;
}
