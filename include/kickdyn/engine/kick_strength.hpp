/// @file kick_strength.hpp
/// The ball model that turns a desired ball distance or ball speed into the kick-foot speed v of the trajectory.
///
/// Units SI. Model (docs/engine.md): the ball rolls with a constant deceleration a after the kick, so a ball leaving
/// at v_ball stops after d = v_ball² / (2a), i.e. v_ball = √(2·a·d) (B-Human's kick planner uses the same law). The
/// foot–ball impact is a one-dimensional collision of the foot's effective mass m_f moving at v with the ball at
/// rest, restitution e: v_ball = (1 + e)·m_f / (m_f + m_b) · v. The foot speed found this way is then capped by the
/// reach limit of the trajectory (KickFootTrajectory reduces v to the largest feasible speed).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

#include <cmath>

namespace kickdyn {

/// Ball and impact parameters. Defaults: the SPL ball since 2016 (100 mm, 44 g), B-Human's 0.3 m/s² rolling
/// deceleration (2025); the foot's effective mass and the restitution are kickdyn's guesses (no source).
template <typename Scalar>
struct BallModel {
  Scalar ball_mass = Scalar(0.044);          ///< m_b [kg]
  Scalar ball_diameter = Scalar(0.100);      ///< [m]
  Scalar rolling_deceleration = Scalar(0.3);  ///< a [m/s²]
  Scalar foot_effective_mass = Scalar(0.3);  ///< m_f [kg], lower leg and foot as seen by the ball
  Scalar restitution = Scalar(0.5);          ///< e in [0, 1]

  bool valid() const noexcept {
    return ball_mass > Scalar(0) && ball_diameter > Scalar(0) && rolling_deceleration > Scalar(0) &&
           foot_effective_mass > Scalar(0) && restitution >= Scalar(0) && restitution <= Scalar(1) &&
           std::isfinite(static_cast<double>(ball_mass + ball_diameter + rolling_deceleration +
                                             foot_effective_mass + restitution));
  }

  /// Ball speed right after the impact of a foot at `foot_speed` [m/s] (1-D collision with restitution).
  Scalar ballSpeedFromFootSpeed(Scalar foot_speed) const noexcept {
    return (Scalar(1) + restitution) * foot_effective_mass / (foot_effective_mass + ball_mass) * foot_speed;
  }
  /// Inverse of ballSpeedFromFootSpeed.
  Scalar footSpeedFromBallSpeed(Scalar ball_speed) const noexcept {
    return ball_speed * (foot_effective_mass + ball_mass) / ((Scalar(1) + restitution) * foot_effective_mass);
  }
  /// v_ball = √(2·a·d) for a rolling distance d [m] under constant deceleration.
  Scalar ballSpeedFromDistance(Scalar distance) const noexcept {
    using std::sqrt;
    return sqrt(Scalar(2) * rolling_deceleration * distance);
  }
  /// d = v_ball² / (2a).
  Scalar distanceFromBallSpeed(Scalar ball_speed) const noexcept {
    return ball_speed * ball_speed / (Scalar(2) * rolling_deceleration);
  }
};

/// What the caller wants of the ball: a distance [m] or a speed [m/s] (the other is ignored).
template <typename Scalar>
struct KickStrength {
  enum class Kind { BallDistance, BallSpeed };
  Kind kind = Kind::BallDistance;
  Scalar value = Scalar(2);
};

/// The foot speed v for `strength` under `model`. InvalidInput for NaN or a bad model, NonPositiveSpeed for a
/// value ≤ 0; foot_speed is untouched then.
template <typename Scalar>
Status footSpeedForStrength(const BallModel<Scalar>& model, const KickStrength<Scalar>& strength,
                            Scalar& foot_speed) noexcept {
  if (!model.valid() || !std::isfinite(static_cast<double>(strength.value))) {
    return Status::InvalidInput;
  }
  if (!(strength.value > Scalar(0))) {
    return Status::NonPositiveSpeed;
  }
  const Scalar ball_speed = strength.kind == KickStrength<Scalar>::Kind::BallDistance
                                ? model.ballSpeedFromDistance(strength.value)
                                : strength.value;
  foot_speed = model.footSpeedFromBallSpeed(ball_speed);
  return Status::Ok;
}

}  // namespace kickdyn
