/// @file kick_run.hpp
/// Runs one started kick of a KickEngine on the SimulatedPlant until the engine is done (or has settled after an
/// abort) and measures it: ZMP tracking, support margin, kick-foot tracking, ball-contact speed. Shared by the
/// nao_kick demo, the engine tests and the benchmark set-up. Not real-time code (it logs into vectors).
///
/// Frames and units: the engine's support-sole frame, SI units.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/simulated_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace kickdyn {

template <typename Scalar>
struct KickRunSummary {
  Status status = Status::Ok;     ///< Ok, or the engine's abort reason
  bool aborted = false;
  long cycles = 0;
  double duration = 0;            ///< cycles · Δt [s]
  double max_zmp_error = 0;       ///< max |estimated − demanded ZMP| while kicking or shifting [m]
  double rms_zmp_error = 0;       ///< RMS of the same [m]
  double max_true_zmp_error = 0;  ///< max |true − demanded ZMP| (plant's ZMP) [m]
  double min_support_margin = std::numeric_limits<double>::infinity();  ///< estimated ZMP inside the polygon [m]
  double min_true_support_margin = std::numeric_limits<double>::infinity();  ///< true ZMP inside the polygon [m]
  double max_foot_error = 0;      ///< max |true kick foot − its demand `delay` cycles earlier| while kicking [m]
  double ball_contact_speed = 0;  ///< true kick-foot speed when it reaches the ball's contact position [m/s]
  double demanded_contact_speed = 0;  ///< trajectory().contactSpeed(): the speed the curve passes the ball at [m/s]
  double timing_speed = 0;        ///< trajectory().speed(): the timing speed v′ the curve was built with [m/s]
  double trajectory_contact_speed = 0;  ///< the trajectory's own speed at the contact line [m/s]
  /// The demanded kick foot's speed over the same cycle as ball_contact_speed (the chord of the demands the plant's
  /// foot followed then, over one Δt): what the plant's backward difference is to be compared with, since the curve's
  /// speed changes within a cycle where it turns after the ball [m/s].
  double sampled_demand_contact_speed = 0;
  double ball_speed = 0;          ///< ball speed after the impact by the engine's ball model [m/s]
  bool contact = false;           ///< the foot reached the ball's contact position
  double max_sole_roll = 0;       ///< largest |roll| of the kick sole demanded while kicking (KickSoleRoll) [rad]
  double max_sole_roll_near_ball = 0;  ///< the same within λ1/2 of the ball reference b (the foot flat there) [rad]
  double settle_time = -1;        ///< after the kick phase: time until |true ZMP error| stays below 5 mm [s]
  long sensor_rejections = 0;
  double kick_duration = 0;       ///< the Kick phase's duration, engine.kickDuration() (≥ the request's T) [s]
  /// The largest |command − previous command| / (Δt · v_max) of the run over every joint and cycle (the first
  /// cycle's from the stance), before any abort; its coordinate and time since start() [s].
  double max_command_rate_ratio = 0;
  Eigen::Index max_command_rate_coordinate = 0;
  double max_command_rate_time = 0;
  long rate_limited_cycles = 0;       ///< cycles in which the engine's rate limiter held a command back
  int max_rate_limited_joints = 0;    ///< most joints held back in one cycle
  /// The engine's joint-motion estimate against the plant's true motion of the same instant (every cycle before
  /// any abort): max over cycles and joints of |θ̂ − θ| [rad], |θ̂̇ − θ̇| [rad/s], and the RMS over both [rad, rad/s].
  double max_angle_estimate_error = 0;
  double max_rate_estimate_error = 0;
  double rms_angle_estimate_error = 0;
  double rms_rate_estimate_error = 0;
};

/// Time series of one run (one row per cycle, columns as `header`).
template <typename Scalar>
struct KickRunLog {
  std::string header;
  std::vector<std::vector<double>> rows;
};

/// Optional corruption of the sensor values, for the tests: called with the cycle and the input before update().
template <typename Scalar>
using SensorTamper = void (*)(long cycle, SensorInput<Scalar>& input);

/// Runs the started `engine` on a plant seeded with `seed`; logs into `log` if not null.
template <typename Scalar>
KickRunSummary<Scalar> runKick(KickEngine<Scalar>& engine, unsigned seed, KickRunLog<Scalar>* log = nullptr,
                               SensorTamper<Scalar> tamper = nullptr) {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const Model<Scalar>& model = engine.model();
  SimulatedPlant<Scalar> plant(model, engine.stance(), engine.cycleTime(), engine.commandDelay(),
                               engine.torsoLinkIndex(), engine.kickLinkIndex(), seed);
  SensorInput<Scalar> input = engine.makeSensorInput();
  JointCommands<Scalar> commands = engine.makeCommands();
  KickRunSummary<Scalar> summary;
  const double dt = static_cast<double>(engine.cycleTime());
  const int delay = engine.commandDelay();
  std::vector<Vector3> demanded_feet(static_cast<std::size_t>(delay), engine.stance().template head<3>() * Scalar(0));
  std::vector<KickPhase> demanded_phases(static_cast<std::size_t>(delay), KickPhase::ShiftZmp);
  Vector3 previous_lagged_demand = Vector3::Zero();
  const auto& trajectory = engine.trajectory();
  const Vector2 ball_reference = trajectory.ballReference();
  const Vector2 direction = trajectory.direction();
  summary.demanded_contact_speed = static_cast<double>(trajectory.contactSpeed());
  summary.timing_speed = static_cast<double>(trajectory.speed());
  // The curve's own speed where it crosses the contact line (the first 1 ms step past it, then bisection to 1 µs):
  // a cubic B-spline through the reference points passes the ball a little faster or slower than the timing speed
  // v it was built with, and where it turns right after the ball (λ2 = 0) its speed changes fast.
  {
    Vector3 position, velocity, acceleration;
    auto past = [&](double time) {
      trajectory.evaluate(static_cast<Scalar>(time), position, velocity, acceleration);
      return (position.template head<2>() - ball_reference).dot(direction) >= Scalar(0);
    };
    for (double t = 0; t <= static_cast<double>(trajectory.duration()); t += 0.001) {
      if (past(t)) {
        double before = std::max(0.0, t - 0.001);
        double after = t;
        while (after - before > 1e-6) {
          const double middle = 0.5 * (before + after);
          (past(middle) ? after : before) = middle;
        }
        static_cast<void>(past(after));
        summary.trajectory_contact_speed = static_cast<double>(velocity.norm());
        break;
      }
    }
  }
  if (log != nullptr) {
    log->header = "t,phase,zmp_d_x,zmp_d_y,zmp_est_x,zmp_est_y,zmp_true_x,zmp_true_y,com_d_x,com_d_y,com_x,com_y,"
                  "com_z,foot_d_x,foot_d_y,foot_d_z,foot_x,foot_y,foot_z,support_margin,zmp_model_x,zmp_model_y";
    for (const auto& name : model.coordinateNames()) log->header += ",cmd_" + name;
    log->rows.clear();
  }
  const long max_cycles =
      static_cast<long>(std::ceil(static_cast<double>(engine.totalDuration()) / dt)) + 5;
  double squared_error_sum = 0;
  long error_samples = 0;
  double last_large_error_time = 0;
  const double kick_end = static_cast<double>(engine.shiftDuration() + engine.kickDuration());
  long abort_cycles = 0;
  summary.kick_duration = static_cast<double>(engine.kickDuration());
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> previous_command = engine.stance();
  double angle_squared_sum = 0;
  double rate_squared_sum = 0;
  double estimate_samples = 0;
  for (long k = 0; k < max_cycles; ++k) {
    plant.sense(input);
    if (tamper != nullptr) tamper(k, input);
    const Status status = engine.update(input, commands);
    if (engine.phase() != KickPhase::Abort) {
      // The estimate of this cycle against the motion the sensors were taken from.
      const auto angle_error = (engine.estimatedAngles() - plant.angles()).template cast<double>().eval();
      const auto rate_error = (engine.estimatedRates() - plant.rates()).template cast<double>().eval();
      summary.max_angle_estimate_error = std::max(summary.max_angle_estimate_error, angle_error.cwiseAbs().maxCoeff());
      summary.max_rate_estimate_error = std::max(summary.max_rate_estimate_error, rate_error.cwiseAbs().maxCoeff());
      angle_squared_sum += angle_error.squaredNorm();
      rate_squared_sum += rate_error.squaredNorm();
      estimate_samples += static_cast<double>(angle_error.size());
    }
    plant.step(commands);
    const KickTelemetry<Scalar>& tm = engine.telemetry();
    if (engine.phase() != KickPhase::Abort) {
      for (Eigen::Index i = 0; i < commands.angles.size(); ++i) {
        const double ratio = std::abs(static_cast<double>(commands.angles(i) - previous_command(i))) /
                             (dt * static_cast<double>(engine.velocityLimits()(i)));
        if (ratio > summary.max_command_rate_ratio) {
          summary.max_command_rate_ratio = ratio;
          summary.max_command_rate_coordinate = i;
          summary.max_command_rate_time = static_cast<double>(tm.time);
        }
      }
    }
    previous_command = commands.angles;
    if (tm.rate_limited_joints > 0) ++summary.rate_limited_cycles;
    summary.max_rate_limited_joints = std::max(summary.max_rate_limited_joints, tm.rate_limited_joints);
    ++summary.cycles;
    if (status == Status::SensorRejected) ++summary.sensor_rejections;
    if (status == Status::BalanceLost || status == Status::Unreachable) {
      summary.status = status;
      summary.aborted = true;
    }
    const double t = static_cast<double>(tm.time);
    if (tm.phase != KickPhase::Abort) {
      const double error = static_cast<double>((tm.estimated_zmp - tm.demanded_zmp).norm());
      summary.max_zmp_error = std::max(summary.max_zmp_error, error);
      squared_error_sum += error * error;
      ++error_samples;
      summary.min_support_margin = std::min(summary.min_support_margin, static_cast<double>(tm.support_margin));
      const Vector2 true_zmp = plant.zmp();
      const double true_error = static_cast<double>((true_zmp - tm.demanded_zmp).norm());
      summary.max_true_zmp_error = std::max(summary.max_true_zmp_error, true_error);
      if (true_error > 0.005 || !std::isfinite(true_error)) last_large_error_time = t;
      // The plant's joints show the command of cycle k − delay + 1; judge the true ZMP in that cycle's polygon.
      const KickPhase lagged_phase = demanded_phases[static_cast<std::size_t>((k + 1) % delay)];
      summary.min_true_support_margin = std::min(
          summary.min_true_support_margin, static_cast<double>(engine.supportPolygon(lagged_phase).signedDistance(true_zmp)));
      const std::size_t slot = static_cast<std::size_t>(k % delay);
      const Vector3 lagged_demand = demanded_feet[static_cast<std::size_t>((k + 1) % delay)];
      if (tm.phase == KickPhase::Kick) {
        const double roll = std::abs(static_cast<double>(tm.kick_sole_roll));
        summary.max_sole_roll = std::max(summary.max_sole_roll, roll);
        const Scalar near = engine.profile().geometry.lambda1 / Scalar(2);
        if ((tm.demanded_kick_foot.template head<2>() - ball_reference).norm() <= near) {
          summary.max_sole_roll_near_ball = std::max(summary.max_sole_roll_near_ball, roll);
        }
      }
      if (lagged_phase == KickPhase::Kick) {
        summary.max_foot_error =
            std::max(summary.max_foot_error, static_cast<double>((plant.kickFootPosition() - lagged_demand).norm()));
        const Vector2 foot = plant.kickFootPosition().template head<2>();
        if (!summary.contact && (foot - ball_reference).dot(direction) >= Scalar(0)) {
          summary.contact = true;
          summary.ball_contact_speed = static_cast<double>(plant.kickFootVelocity().norm());
          summary.sampled_demand_contact_speed =
              static_cast<double>((lagged_demand - previous_lagged_demand).norm()) / dt;
        }
      }
      previous_lagged_demand = lagged_demand;
      demanded_feet[slot] = tm.demanded_kick_foot;
      demanded_phases[slot] = tm.phase;
    }
    if (log != nullptr) {
      std::vector<double> row = {t,
                                 static_cast<double>(static_cast<int>(tm.phase)),
                                 double(tm.demanded_zmp.x()), double(tm.demanded_zmp.y()),
                                 double(tm.estimated_zmp.x()), double(tm.estimated_zmp.y()),
                                 double(plant.zmp().x()), double(plant.zmp().y()),
                                 double(tm.demanded_com.x()), double(tm.demanded_com.y()),
                                 double(tm.commanded_com.x()), double(tm.commanded_com.y()),
                                 double(tm.commanded_com.z()),
                                 double(tm.demanded_kick_foot.x()), double(tm.demanded_kick_foot.y()),
                                 double(tm.demanded_kick_foot.z()),
                                 double(plant.kickFootPosition().x()), double(plant.kickFootPosition().y()),
                                 double(plant.kickFootPosition().z()), double(tm.support_margin),
                                 double(tm.model_zmp.x()), double(tm.model_zmp.y())};
      for (Eigen::Index i = 0; i < commands.angles.size(); ++i) row.push_back(double(commands.angles(i)));
      log->rows.push_back(row);
    }
    if (engine.phase() == KickPhase::Done) break;
    if (engine.phase() == KickPhase::Abort && static_cast<double>(++abort_cycles) * dt > static_cast<double>(engine.config().abort_duration) + 0.1) break;
  }
  summary.duration = static_cast<double>(summary.cycles) * dt;
  summary.rms_zmp_error = error_samples > 0 ? std::sqrt(squared_error_sum / static_cast<double>(error_samples)) : 0.0;
  if (estimate_samples > 0) {
    summary.rms_angle_estimate_error = std::sqrt(angle_squared_sum / estimate_samples);
    summary.rms_rate_estimate_error = std::sqrt(rate_squared_sum / estimate_samples);
  }
  summary.settle_time = std::max(0.0, last_large_error_time - kick_end);
  summary.ball_speed = static_cast<double>(engine.config().ball.ballSpeedFromFootSpeed(Scalar(summary.ball_contact_speed)));
  return summary;
}

// Compiled once with the engine where a program says so (kick_engine.hpp, KICKDYN_EXTERN_ENGINE_*).
#ifdef KICKDYN_EXTERN_ENGINE_DOUBLE
extern template KickRunSummary<double> runKick(KickEngine<double>&, unsigned, KickRunLog<double>*,
                                               SensorTamper<double>);
#endif
#ifdef KICKDYN_EXTERN_ENGINE_FLOAT
extern template KickRunSummary<float> runKick(KickEngine<float>&, unsigned, KickRunLog<float>*, SensorTamper<float>);
#endif

}  // namespace kickdyn
