/// @file kick_foot_trajectory.hpp
/// The online kick-foot trajectory (Wenk & Röfer 2014, Sect. 2): contact point, reference points, knot times,
/// de Boor points and the largest foot speed that keeps the whole curve within the kick leg's reach.
///
/// Frame: the support-foot sole frame (x forward, y left, z up), SI units; the curve is the path of the kick-foot
/// sole origin, the foot's orientation stays that of the support foot. Contact point and contour are in the
/// kick-foot sole frame. build() and evaluate() are noexcept and allocate nothing; a refused request leaves a
/// named Status and a message, never a NaN curve: the curve and its accessors keep the last successful build.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/kick/kick_geometry.hpp"
#include "kickdyn/kick/kick_request.hpp"
#include "kickdyn/status.hpp"
#include "kickdyn/trajectory/bezier.hpp"
#include "kickdyn/trajectory/centripetal_timing.hpp"
#include "kickdyn/trajectory/clamped_bspline.hpp"
#include "kickdyn/trajectory/spline_reach.hpp"

#include <algorithm>

namespace kickdyn {

/// A built kick-foot trajectory and everything it was built from. Default-constructed it is refused
/// (Status::InvalidInput) and evaluates to the origin at rest.
template <typename Scalar>
class KickFootTrajectory {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Spline = ClampedCubicBSpline<Scalar, 3, 6>;
  using ReferencePoints = Eigen::Matrix<Scalar, 3, 6>;
  using Knots = Eigen::Matrix<Scalar, 6, 1>;

  using Stretch = typename CentripetalTimingParameters<Scalar>::Stretch;

  /// Builds the trajectory for `request` with `geometry` (the right-foot description, mirrored for a left kick).
  /// On success status() is Ok; the curve passes the ball at contactSpeed() = request.speed (to 1e-4 relative) when
  /// that is reachable, else at the largest contact speed found feasible; speed() is the timing speed giving it.
  Status build(const KickGeometry<Scalar>& geometry, const KickRequest<Scalar>& request) noexcept {
    return build(geometry, request, Stretch::Ones());
  }
  /// The same with the segment durations of the paper's timing for T stretched by `segment_stretch`
  /// (CentripetalTimingParameters::segment_stretch; finite, > 0): duration() is then Σ σi·Δi, not request.duration;
  /// the contact speed is still request.speed (the timing speed is found for the stretched knots).
  Status build(const KickGeometry<Scalar>& geometry, const KickRequest<Scalar>& request,
               const Stretch& segment_stretch) noexcept;

  Status status() const noexcept { return status_; }
  /// Why the request was refused (a static string; "ok" on success).
  const char* message() const noexcept { return message_; }

  /// Position, velocity, acceleration of the kick-foot origin at time t ∈ [0, T] (clamped outside).
  void evaluate(Scalar t, Vector3& position, Vector3& velocity, Vector3& acceleration) const noexcept {
    spline_.evaluate(t, position, velocity, acceleration);
  }

  const Spline& spline() const noexcept { return spline_; }
  Scalar requestedSpeed() const noexcept { return requested_speed_; }
  /// The timing speed v′ of the built curve: its ball segment r2 → r3 is timed Δ2 = (λ1 + λ2)/v′ (Sect. 2).
  Scalar speed() const noexcept { return speed_; }
  /// |B′(t_c)|: the curve's own speed where the kick-foot origin crosses the ball reference point's normal line
  /// ((B(t_c) − b)·d = 0, between r2 and r3). The spline is not straight at constant speed between r2 and r3, so
  /// this differs from the timing speed by several per cent; build() chooses the timing speed to make it v.
  Scalar contactSpeed() const noexcept { return contact_speed_; }
  /// t_c [s].
  Scalar contactTime() const noexcept { return contact_time_; }
  /// The time the curve takes [s]: the request's T, or more when segments were stretched (build()).
  Scalar duration() const noexcept { return kicked_duration_; }
  /// The request's T, to which the paper's timing rule was applied [s].
  Scalar requestedDuration() const noexcept { return duration_; }
  /// The stretch of the segment durations of the built curve (all 1: the paper's timing).
  const Stretch& segmentStretch() const noexcept { return timing_.segment_stretch; }
  KickFoot kickFoot() const noexcept { return kick_foot_; }
  const Vector2& ball() const noexcept { return ball_; }
  /// Unit kick direction d.
  const Vector2& direction() const noexcept { return direction_; }
  Scalar contactParameter() const noexcept { return contact_parameter_; }
  /// C_foot(t_bc) in the kick-foot frame.
  const Vector2& contactPoint() const noexcept { return contact_point_; }
  /// Ball reference point b = p_ball − C_foot(t_bc).
  const Vector2& ballReference() const noexcept { return ball_reference_; }
  const CubicBezier<Scalar, 2>& footContour() const noexcept { return foot_contour_; }
  const Vector3& kickHip() const noexcept { return kick_hip_; }
  Scalar maxReach() const noexcept { return max_reach_; }
  const ReferencePoints& referencePoints() const noexcept { return reference_points_; }
  const Knots& knots() const noexcept { return spline_.times(); }
  /// Farthest point of the built curve from the kick hip.
  const FarthestPoint<Scalar>& farthestPoint() const noexcept { return farthest_; }
  /// True when the requested contact speed was out of reach and the curve was slowed (contactSpeed() < requested).
  bool speedReduced() const noexcept { return speed_reduced_; }
  /// The curve at the requested speed (unreachable in parts when speedReduced()); equals spline() otherwise.
  const Spline& requestedSpeedSpline() const noexcept { return requested_spline_; }

 private:
  Status refuse(Status status, const char* message) noexcept {
    status_ = status;
    message_ = message;
    return status;
  }

  /// Knots and spline for speed v; excess = max ‖B − hip‖² − d_max² (≤ 0: reachable).
  Status curveAtSpeed(Scalar v, Spline& spline, FarthestPoint<Scalar>& farthest, Scalar& excess) const noexcept {
    Knots knots = Knots::Zero();
    const Status timing = centripetalKickTiming(reference_points_, duration_, v, timing_, knots);
    if (timing != Status::Ok) {
      return timing;
    }
    const Status interpolation = spline.interpolate(knots, reference_points_);
    if (interpolation != Status::Ok) {
      return interpolation;
    }
    farthest = kickdyn::farthestPoint(spline, kick_hip_);
    excess = farthest.squared_distance - max_reach_ * max_reach_;
    return Status::Ok;
  }

  Status searchSpeed(Scalar requested) noexcept;

  /// t_c with (B(t_c) − b)·d = 0 on the ball segment [t2, t3] (bisection; (B − b)·d is −λ1 at t2 and λ2 at t3) and
  /// |B′(t_c)|.
  static void contactOf(const Spline& spline, const Vector2& b, const Vector2& d, Scalar& time,
                        Scalar& speed) noexcept {
    Scalar low = spline.times()(2);
    Scalar high = spline.times()(3);
    Vector3 position, velocity, acceleration;
    for (int i = 0; i < 60 && high - low > Scalar(0); ++i) {
      const Scalar middle = Scalar(0.5) * (low + high);
      if (!(middle > low && middle < high)) {
        break;
      }
      spline.evaluate(middle, position, velocity, acceleration);
      ((position.template head<2>() - b).dot(d) < Scalar(0) ? low : high) = middle;
    }
    time = Scalar(0.5) * (low + high);
    spline.evaluate(time, position, velocity, acceleration);
    speed = velocity.norm();
  }

  /// The timing speed whose curve passes the ball at `contact` (fixed point v ← v·contact/|B′(t_c)|, the contact
  /// speed being nearly proportional to the timing speed); `contact` itself if no curve can be built on the way.
  Scalar timingSpeedFor(Scalar contact, const Vector2& b, const Vector2& d) const noexcept {
    using std::abs;
    Scalar v = contact;
    Spline spline;
    FarthestPoint<Scalar> farthest;
    Scalar excess(0);
    for (int i = 0; i < 12; ++i) {
      if (curveAtSpeed(v, spline, farthest, excess) != Status::Ok) {
        return i == 0 ? contact : v;
      }
      Scalar time(0), speed(0);
      contactOf(spline, b, d, time, speed);
      if (!(speed > Scalar(0))) {
        return v;
      }
      const Scalar next = v * contact / speed;
      if (abs(next - v) <= Scalar(1e-6) * v) {
        return next;
      }
      v = next;
    }
    return v;
  }

  Status status_ = Status::InvalidInput;
  const char* message_ = "not built";
  Spline spline_;
  Spline requested_spline_;
  FarthestPoint<Scalar> farthest_;
  CentripetalTimingParameters<Scalar> timing_;
  Scalar requested_speed_ = Scalar(0);
  Scalar speed_ = Scalar(0);
  Scalar contact_speed_ = Scalar(0);
  Scalar contact_time_ = Scalar(0);
  Scalar duration_ = Scalar(0);
  Scalar kicked_duration_ = Scalar(0);
  KickFoot kick_foot_ = KickFoot::Right;
  Vector2 ball_ = Vector2::Zero();
  Vector2 direction_ = Vector2::UnitX();
  Scalar contact_parameter_ = Scalar(0);
  Vector2 contact_point_ = Vector2::Zero();
  Vector2 ball_reference_ = Vector2::Zero();
  CubicBezier<Scalar, 2> foot_contour_;
  Vector3 kick_hip_ = Vector3::Zero();
  Scalar max_reach_ = Scalar(0);
  ReferencePoints reference_points_ = ReferencePoints::Zero();
  bool speed_reduced_ = false;
};

template <typename Scalar>
Status KickFootTrajectory<Scalar>::build(const KickGeometry<Scalar>& right_geometry,
                                         const KickRequest<Scalar>& request, const Stretch& segment_stretch) noexcept {
  using std::sqrt;
  if (!right_geometry.plausible()) {
    return refuse(Status::InvalidInput, "kick geometry is not valid (KickGeometry::validate() names the value)");
  }
  if (!request.ball.allFinite() || !request.direction.allFinite() || !isFinite(request.duration) ||
      !isFinite(request.speed)) {
    return refuse(Status::InvalidInput, "ball, direction, duration and speed must be finite");
  }
  if (!segment_stretch.allFinite() || !(segment_stretch.minCoeff() > Scalar(0))) {
    return refuse(Status::InvalidInput, "segment stretch factors must be finite and positive");
  }
  if (!(request.duration > Scalar(0))) {
    return refuse(Status::NonPositiveDuration, "duration must be positive");
  }
  if (!(request.speed > Scalar(0))) {
    return refuse(Status::NonPositiveSpeed, "speed must be positive");
  }
  const Scalar direction_norm = request.direction.norm();
  if (!(direction_norm > sqrt(std::numeric_limits<Scalar>::min())) || !isFinite(direction_norm)) {
    return refuse(Status::ZeroDirection, "kick direction has (near) zero length");
  }
  const Vector2 d = request.direction / direction_norm;
  const KickGeometry<Scalar> geometry = right_geometry.forFoot(request.kick_foot);
  const Scalar inward = KickGeometry<Scalar>::inwardSign(request.kick_foot);

  // Contact point on the contour and ball reference point: b + C_foot(t_bc) = p_ball (Wenk & Röfer 2014, eq. (3)).
  Scalar contact_parameter(0);
  if (foremostContactParameter(geometry.foot_contour, d, contact_parameter) != Status::Ok) {
    return refuse(Status::NoContactPoint, "no point of the front contour faces the kick direction");
  }
  const Vector2 contact_point = geometry.foot_contour.position(contact_parameter);
  const Vector2 b = request.ball - contact_point;

  // s1, s2: the kick line b + λd meets the circle of radius r around the support hip (Wenk & Röfer 2014, Fig. 1b).
  const Vector2 hip_xy = geometry.support_hip.template head<2>();
  const Vector2 w = b - (hip_xy + geometry.strike_centre_shift);
  const Scalar half_b = w.dot(d);
  const Scalar discriminant = half_b * half_b - (w.squaredNorm() - geometry.strike_radius * geometry.strike_radius);
  if (!(discriminant > Scalar(0))) {
    return refuse(Status::BallOutOfReach, "the kick line misses the strike circle around the support hip");
  }
  const Scalar root = sqrt(discriminant);
  Scalar behind = -half_b - root;  // λ of s1
  Scalar ahead = -half_b + root;   // λ of s2
  // Both also stay reach_margin inside the kick leg's reach: the reach sphere cut by the strike plane is a disc.
  const Scalar h = geometry.strike_plane_height;
  const Scalar vertical = geometry.kick_hip.z() - h;
  const Scalar inner_reach = geometry.max_reach - geometry.reach_margin;
  const Scalar disc_squared = inner_reach * inner_reach - vertical * vertical;
  const Vector2 w_kick = b - geometry.kick_hip.template head<2>();
  const Scalar half_b_kick = w_kick.dot(d);
  const Scalar discriminant_kick = half_b_kick * half_b_kick - (w_kick.squaredNorm() - disc_squared);
  if (!(disc_squared > Scalar(0)) || !(discriminant_kick > Scalar(0))) {
    return refuse(Status::BallOutOfReach, "the kick line lies outside the kick leg's reach in the strike plane");
  }
  const Scalar root_kick = sqrt(discriminant_kick);
  behind = std::max(behind, -half_b_kick - root_kick);
  ahead = std::min(ahead, -half_b_kick + root_kick);
  // Pull s2 (and s1) back towards b until the foot keeps the margin to the support leg (lateral coordinate
  // towards it).
  const Scalar lateral_limit = inward * hip_xy.y() - geometry.support_leg_margin;
  const Scalar lateral_b = inward * b.y();
  const Scalar lateral_d = inward * d.y();
  if (lateral_b + lateral_d * geometry.lambda2 > lateral_limit ||
      lateral_b - lateral_d * geometry.lambda1 > lateral_limit) {
    return refuse(Status::DirectionIntoSupportLeg,
                  "the ball segment would cross the safety margin to the support leg");
  }
  bool pulled_back = false;
  if (lateral_d > Scalar(0) && lateral_b + lateral_d * ahead > lateral_limit) {
    ahead = (lateral_limit - lateral_b) / lateral_d;
    pulled_back = true;
  }
  bool pulled_in = false;
  if (lateral_d < Scalar(0) && lateral_b + lateral_d * behind > lateral_limit) {
    behind = (lateral_limit - lateral_b) / lateral_d;
    pulled_in = true;
  }
  if (!(behind <= -geometry.lambda1 - geometry.min_segment_length)) {
    if (pulled_in) {
      return refuse(Status::DirectionIntoSupportLeg,
                    "the kick direction leaves no room to strike out beside the support leg");
    }
    return refuse(Status::BallOutOfReach, "ball too far out: no room to strike out within reach");
  }
  if (!(ahead >= geometry.lambda2 + geometry.min_segment_length)) {
    if (pulled_back) {
      return refuse(Status::DirectionIntoSupportLeg,
                    "the kick direction leaves no room to swing out before the support leg");
    }
    return refuse(Status::BallOutOfReach, "ball too far forward: no room to swing out within reach");
  }

  // r0 = start, r1 = s1, r2 = b − λ1 d, r3 = b + λ2 d, r4 = s2, r5 = end (ERRATA, "six reference points").
  ReferencePoints points;
  const Scalar offsets[4] = {behind, -geometry.lambda1, geometry.lambda2, ahead};
  points.col(0) = geometry.start;
  for (int i = 0; i < 4; ++i) {
    const Vector2 xy = b + offsets[i] * d;
    points.col(i + 1) = Vector3(xy.x(), xy.y(), h);
  }
  points.col(5) = geometry.end;
  const Scalar reach_squared = geometry.max_reach * geometry.max_reach;
  for (int i = 1; i < 5; ++i) {
    if ((points.col(i) - geometry.kick_hip).squaredNorm() > reach_squared) {
      return refuse(Status::BallOutOfReach, i == 2 || i == 3
                                                ? "the ball segment lies beyond the kick leg's reach"
                                                : "strike-out or swing point beyond the kick leg's reach");
    }
  }

  // The search reads these members; on a refusal they go back to the last built curve's.
  const ReferencePoints previous_points = reference_points_;
  const Vector3 previous_hip = kick_hip_;
  const Scalar previous_reach = max_reach_;
  const CentripetalTimingParameters<Scalar> previous_timing = timing_;
  const Scalar previous_duration = duration_;
  const Scalar previous_requested_speed = requested_speed_;
  reference_points_ = points;
  kick_hip_ = geometry.kick_hip;
  max_reach_ = geometry.max_reach;
  timing_ = geometry.timing();
  timing_.segment_stretch = segment_stretch;
  duration_ = request.duration;
  requested_speed_ = request.speed;
  // The timing speed that makes the curve pass the ball at the requested speed; if a longer Δ2 leaves no time, the
  // requested speed as timing speed (the curve then passes the ball a little faster or slower, contactSpeed()).
  Scalar timing_speed = timingSpeedFor(request.speed, b, d);
  if (!(timing_speed > Scalar(0)) || !isFinite(timing_speed)) {
    timing_speed = request.speed;
  }
  Status speed_status = searchSpeed(timing_speed);
  if (speed_status == Status::DurationTooShort && timing_speed != request.speed) {
    speed_status = searchSpeed(request.speed);
  }
  if (speed_status != Status::Ok) {
    reference_points_ = previous_points;
    kick_hip_ = previous_hip;
    max_reach_ = previous_reach;
    timing_ = previous_timing;
    duration_ = previous_duration;
    requested_speed_ = previous_requested_speed;
    return speed_status;
  }
  kick_foot_ = request.kick_foot;
  ball_ = request.ball;
  direction_ = d;
  contact_parameter_ = contact_parameter;
  contact_point_ = contact_point;
  ball_reference_ = b;
  foot_contour_ = geometry.foot_contour;
  contactOf(spline_, b, d, contact_time_, contact_speed_);
  kicked_duration_ = spline_.endTime();
  status_ = Status::Ok;
  message_ = "ok";
  return Status::Ok;
}

/// The largest v′ ≤ v whose whole curve is within reach (Wenk & Röfer 2014, eq. (7), corrected): reachability is
/// checked exactly (farthestPoint); if v fails, v is lowered towards the timing limit (quarter steps, or aimed past
/// the secant root of the last two unreachable speeds) until a reachable speed is found, and the boundary between
/// that speed and the last unreachable one is located by the Illinois variant of regula falsi on
/// excess(v) = max‖B − hip‖² − d_max², recomputing the maximum every time, until v is known to 1e-10 relative
/// (4 ulps in float) or the curve touches the reach to 1e-12·d_max². The answer is always a speed whose curve was
/// checked reachable.
template <typename Scalar>
Status KickFootTrajectory<Scalar>::searchSpeed(Scalar requested) noexcept {
  using std::abs;
  Spline candidate;
  FarthestPoint<Scalar> farthest;
  Scalar excess_high(0);
  const Status first = curveAtSpeed(requested, candidate, farthest, excess_high);
  if (first == Status::DurationTooShort) {
    return refuse(first, "duration too short for the ball and return segments at this speed");
  }
  if (first != Status::Ok) {
    return refuse(first, "reference points too close together");
  }
  const Spline requested_curve = candidate;
  if (!(excess_high > Scalar(0))) {
    requested_spline_ = requested_curve;
    spline_ = candidate;
    farthest_ = farthest;
    speed_ = requested;
    speed_reduced_ = false;
    return Status::Ok;
  }

  const Scalar return_length = (reference_points_.col(5) - reference_points_.col(4)).norm();
  const Scalar v_min = minimumTimingSpeed(duration_, return_length, timing_);
  Scalar v_high = requested;
  Scalar v_low(0);
  Scalar excess_low(0);
  Spline low_spline;
  FarthestPoint<Scalar> low_farthest;
  bool found = false;
  // Lower v: first a quarter of the way towards v_min, then aiming past the secant root of the last two
  // unreachable speeds (by half their distance to it), falling back to quarter steps when the secant is no use.
  Scalar v_previous(0);
  Scalar excess_previous(0);
  for (int step = 0; step < 48 && !found; ++step) {
    Scalar v = v_min + Scalar(0.75) * (v_high - v_min);
    if (step > 0 && excess_previous > excess_high) {
      const Scalar root_estimate =
          v_high - excess_high * (v_previous - v_high) / (excess_previous - excess_high);
      const Scalar aimed = root_estimate - Scalar(0.5) * (v_high - root_estimate);
      if (aimed > v_min + Scalar(0.25) * (v_high - v_min) && aimed < v_high) {
        v = aimed;
      }
    }
    Scalar excess(0);
    if (!(v < v_high) || !(v > v_min) || curveAtSpeed(v, candidate, farthest, excess) != Status::Ok) {
      break;
    }
    if (excess > Scalar(0)) {
      v_previous = v_high;
      excess_previous = excess_high;
      v_high = v;
      excess_high = excess;
    } else {
      v_low = v;
      excess_low = excess;
      low_spline = candidate;
      low_farthest = farthest;
      found = true;
    }
  }
  if (!found) {
    return refuse(Status::NoFeasibleSpeed, "no foot speed keeps the whole trajectory within the kick leg's reach");
  }

  // Illinois: regula falsi that halves the stale end's value when the same end is kept twice.
  int kept_side = 0;
  // Done when v is known to 1e-10 relative (a few ulps in float), or the curve touches the reach to 1e-12.
  const Scalar epsilon = Eigen::NumTraits<Scalar>::epsilon();
  const Scalar tolerance = Scalar(4) * epsilon > Scalar(1e-10) ? Scalar(4) * epsilon : Scalar(1e-10);
  const Scalar touching = Scalar(1e-12) * max_reach_ * max_reach_;
  for (int iteration = 0; iteration < 100; ++iteration) {
    if (v_high - v_low <= tolerance * v_high || -excess_low <= touching) {
      break;
    }
    Scalar v = v_high - excess_high * (v_high - v_low) / (excess_high - excess_low);
    if (!(v > v_low && v < v_high)) {
      v = Scalar(0.5) * (v_low + v_high);
      if (!(v > v_low && v < v_high)) {
        break;
      }
    }
    Scalar excess(0);
    if (curveAtSpeed(v, candidate, farthest, excess) != Status::Ok) {
      break;  // cannot happen above v_min; keep the checked v_low
    }
    if (excess > Scalar(0)) {
      v_high = v;
      excess_high = excess;
      if (kept_side == -1) {
        excess_low *= Scalar(0.5);
      }
      kept_side = -1;
    } else {
      v_low = v;
      excess_low = excess;
      low_spline = candidate;
      low_farthest = farthest;
      if (kept_side == 1) {
        excess_high *= Scalar(0.5);
      }
      kept_side = 1;
    }
  }
  requested_spline_ = requested_curve;
  spline_ = low_spline;
  farthest_ = low_farthest;
  speed_ = v_low;
  speed_reduced_ = true;
  return Status::Ok;
}

}  // namespace kickdyn
