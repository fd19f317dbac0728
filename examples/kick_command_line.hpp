/// @file kick_command_line.hpp
/// The kick options nao_kick and nao_kick_sim share (--balancer, --foot, --ball, --direction, --duration, --speed,
/// --robot, --foot-contour, --out) and how they become the engine's configuration and the kick request. The ball and
/// the direction are given for the right foot and mirrored (y, angle) for the left, so that one command line
/// describes the same kick for either foot. SI units and degrees, support-foot sole frame.
#pragma once

#include "kickdyn/engine/engine_config.hpp"
#include "kickdyn/kick/kick_request.hpp"
#include "kickdyn/robots/nao_kick_geometry.hpp"
#include "cli_util.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <utility>

namespace kickdyn_examples {

struct KickCommandLine {
  std::string balancer = "preview";
  std::string foot = "right";
  std::string ball = "0.15,-0.09";
  double direction = 0.0;
  double duration = 0.9;
  double speed = 1.0;
  std::string robot = "nao-v5";
  std::string foot_contour;  ///< empty: the engine's default
  std::string out;

  explicit KickCommandLine(std::string default_out) : out(std::move(default_out)) {}

  void addTo(CLI::App& app) {
    app.add_option("--balancer", balancer, "lqr or preview")->check(CLI::IsMember({"lqr", "preview"}));
    app.add_option("--foot", foot, "kick foot: left or right")->check(CLI::IsMember({"left", "right"}));
    app.add_option("--ball", ball, "ball position X,Y [m] in the support sole (right foot; y mirrored for the left)");
    app.add_option("--direction", direction, "kick direction [deg] from x towards y (mirrored for the left foot)");
    app.add_option("--duration", duration, "kick-foot motion time T [s]");
    app.add_option("--speed", speed, "foot speed v at the ball [m/s]");
    app.add_option("--robot", robot, "nao-v5 or nao-v6")->check(CLI::IsMember({"nao-v5", "nao-v6"}));
    app.add_option("--foot-contour", foot_contour,
                   "the kick foot's contact contour: sole (the sole outline's front) or bhuman2013 (the paper's)")
        ->check(CLI::IsMember({"sole", "bhuman2013"}));
    app.add_option("--out", out, "output directory");
  }

  /// Robot version, balancer and kick foot into config, the kick into request. False, with the reason in message,
  /// for a malformed --ball.
  bool apply(kickdyn::KickEngineConfig<double>& config, kickdyn::KickRequest<double>& request,
             std::string& message) const {
    double x = 0.0;
    double y = 0.0;
    if (!parsePair(ball, x, y)) {
      message = "--ball must be X,Y, got '" + ball + "'";
      return false;
    }
    config.version = robot == "nao-v6" ? kickdyn::nao::Version::V6 : kickdyn::nao::Version::V5;
    config.balancer = balancer == "lqr" ? kickdyn::BalancerKind::Lqr : kickdyn::BalancerKind::Preview;
    config.kick_foot = foot == "left" ? kickdyn::KickFoot::Left : kickdyn::KickFoot::Right;
    const double mirror = foot == "left" ? -1.0 : 1.0;
    if (foot_contour == "sole") {
      config.geometry.foot_contour = kickdyn::nao::rightSoleFrontContour<double>();
    } else if (foot_contour == "bhuman2013") {
      config.geometry.foot_contour = kickdyn::nao::rightFootFrontContour<double>();
    }
    request.kick_foot = config.kick_foot;
    request.ball = Eigen::Vector2d(x, mirror * y);
    request.direction = kickdyn::KickRequest<double>::directionFromDegrees(mirror * direction);
    request.duration = duration;
    request.speed = speed;
    return true;
  }
};

}  // namespace kickdyn_examples
