/// @file status.hpp
/// The result code of every per-cycle call and of every configuration step that can be refused.
///
/// Per-cycle calls are noexcept and return a Status; configuration may throw std::invalid_argument instead.
/// statusName() gives the stable snake_case name that the example programs print as JSON "status".
#pragma once

#include <string_view>

namespace kickdyn {

enum class Status {
  Ok,
  // generic input checks
  InvalidInput,          ///< NaN/Inf or otherwise malformed numbers
  DimensionMismatch,     ///< sizes of the arguments do not fit the model
  // trajectory and kick request
  NonPositiveDuration,   ///< T <= 0
  NonPositiveSpeed,      ///< v <= 0
  ZeroDirection,         ///< kick direction of (near) zero length
  KnotsNotIncreasing,    ///< interpolation times not strictly increasing
  DurationTooShort,      ///< the requested T leaves no time for the free segments
  BallOutOfReach,        ///< the ball contact segment lies outside the kick leg's reach
  DirectionIntoSupportLeg,  ///< the kick would drive the foot through the support leg
  NoFeasibleSpeed,       ///< no foot speed keeps the whole curve within reach
  NoContactPoint,        ///< no point of the foot contour has its tangent orthogonal to the direction
  FeetCollide,           ///< the kick foot's sole would pass through (or too close to) the support foot's
  BallOverlapsFoot,      ///< the ball lies on (or too close to) the resting kick foot or the support foot
  // dynamics
  NoGroundContact,       ///< vertical ground force not clearly positive: the ZMP does not exist
  // control
  NotStabilizable,
  NotDetectable,
  NotSymmetric,
  NotPositiveSemiDefinite,
  NotPositiveDefinite,
  NotConverged,
  // estimation and engine
  SensorRejected,
  Unreachable,
  BalanceLost,
  // kick planning (appended: the values above stay)
  DurationTooLong,       ///< segments stretched for the joint rates would make the kick outlast max_kick_duration
  JointRatesExceeded,    ///< refused: the re-timed kick's predicted joint rates still exceed the allowed fraction
};

/// Stable snake_case name of a status, e.g. "ok", "ball_out_of_reach".
constexpr std::string_view statusName(Status status) noexcept {
  switch (status) {
    case Status::Ok: return "ok";
    case Status::InvalidInput: return "invalid_input";
    case Status::DimensionMismatch: return "dimension_mismatch";
    case Status::NonPositiveDuration: return "non_positive_duration";
    case Status::NonPositiveSpeed: return "non_positive_speed";
    case Status::ZeroDirection: return "zero_direction";
    case Status::KnotsNotIncreasing: return "knots_not_increasing";
    case Status::DurationTooShort: return "duration_too_short";
    case Status::BallOutOfReach: return "ball_out_of_reach";
    case Status::DirectionIntoSupportLeg: return "direction_into_support_leg";
    case Status::NoFeasibleSpeed: return "no_feasible_speed";
    case Status::NoContactPoint: return "no_contact_point";
    case Status::FeetCollide: return "feet_collide";
    case Status::BallOverlapsFoot: return "ball_overlaps_foot";
    case Status::NoGroundContact: return "no_ground_contact";
    case Status::NotStabilizable: return "not_stabilizable";
    case Status::NotDetectable: return "not_detectable";
    case Status::NotSymmetric: return "not_symmetric";
    case Status::NotPositiveSemiDefinite: return "not_positive_semi_definite";
    case Status::NotPositiveDefinite: return "not_positive_definite";
    case Status::NotConverged: return "not_converged";
    case Status::SensorRejected: return "sensor_rejected";
    case Status::Unreachable: return "unreachable";
    case Status::BalanceLost: return "balance_lost";
    case Status::DurationTooLong: return "duration_too_long";
    case Status::JointRatesExceeded: return "joint_rates_exceeded";
  }
  return "unknown";
}

}  // namespace kickdyn
