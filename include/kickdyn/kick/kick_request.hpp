/// @file kick_request.hpp
/// What the caller asks of one kick: where the ball is, where it should go, how long and how fast, which foot.
///
/// Frame: the support-foot sole frame (x forward, y left, z up, origin on the sole below the ankle), SI units.
#pragma once

#include "kickdyn/config.hpp"

namespace kickdyn {

enum class KickFoot { Left, Right };

/// One kick request (Wenk & Röfer 2014, Sect. 2: ball position, kick direction, duration T, contact speed v).
template <typename Scalar>
struct KickRequest {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  Vector2 ball = Vector2(Scalar(0.15), Scalar(-0.1));  ///< ball position on the ground plane [m]
  Vector2 direction = Vector2::UnitX();                 ///< kick direction (any length > 0; normalised on use)
  Scalar duration = Scalar(0.9);                        ///< T, duration of the kick-foot motion [s]
  Scalar speed = Scalar(1);                             ///< v, foot speed along the ball segment [m/s]
  KickFoot kick_foot = KickFoot::Right;

  /// The unit direction at `degrees` from x towards y (counter-clockwise seen from above).
  static Vector2 directionFromDegrees(Scalar degrees) noexcept {
    using std::cos;
    using std::sin;
    const Scalar radians = degrees * Scalar(EIGEN_PI) / Scalar(180);
    return Vector2(cos(radians), sin(radians));
  }
};

}  // namespace kickdyn
