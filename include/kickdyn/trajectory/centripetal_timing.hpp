/// @file centripetal_timing.hpp
/// Knot times of the kick-foot spline: how long the foot takes from each reference point to the next.
///
/// Six reference points r0 … r5 (any length unit, kickdyn: m), duration T [s], ball-contact speed v [unit/s].
/// Δ2 = (λ1 + λ2)/v for the ball segment, Δ4 = 4‖r5 − r4‖/v for the way back at v/4, capped at cap·T (ERRATA: the
/// paper's reference implementation capped it at T/3, which is our default), and Δ0, Δ1, Δ3 proportional to the
/// square root of their chord lengths (centripetal parameterisation, Farin 2002) filling the rest of T. Beyond the
/// paper: each Δi may then be stretched by a factor (segment_stretch, default 1), which makes the knots end after T
/// (the kick engine slows the segments where the joints would be too fast, docs/engine.md).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

#include <limits>

namespace kickdyn {

/// Timing parameters. `return_cap_fraction` caps Δ4 at that fraction of T; +∞ disables the cap (the paper as
/// printed). Default 1/3, the reference implementation's choice (ERRATA, "Δ4 rule").
template <typename Scalar>
struct CentripetalTimingParameters {
  using Stretch = Eigen::Matrix<Scalar, 5, 1>;
  Scalar contact_length = Scalar(0.11);  ///< λ1 + λ2 [m], the ball segment's length
  Scalar return_cap_fraction = Scalar(1) / Scalar(3);
  /// Δi ← segment_stretch(i)·Δi after the rule (finite, > 0; all 1: the paper's timing, ending at T). A stretched
  /// segment is run slower; the others keep their durations, so the knots end at Σ Δi instead of T.
  Stretch segment_stretch = Stretch::Ones();
};

/// Knot times t0 = 0 < t1 < … < t5 = T for the six reference points (columns of `points`); with
/// parameters.segment_stretch ≠ 1, t5 = Σ σi·Δi.
/// Refused: InvalidInput (NaN/Inf anywhere, λ1+λ2 ≤ 0, cap ≤ 0, a stretch not finite and > 0), NonPositiveDuration (T ≤ 0), NonPositiveSpeed
/// (v ≤ 0), DurationTooShort (Δ2 + Δ4 ≥ T: nothing left for the free segments), KnotsNotIncreasing
/// (two consecutive reference points coincide). `knots` is written only on success.
/// (Wenk & Röfer 2014, Sect. 2, Δ rules, corrected: Δ4 capped)
template <typename Scalar, typename PointsDerived>
Status centripetalKickTiming(const Eigen::MatrixBase<PointsDerived>& points, Scalar duration, Scalar speed,
                             const CentripetalTimingParameters<Scalar>& parameters,
                             Eigen::Matrix<Scalar, 6, 1>& knots) noexcept {
  using std::sqrt;
  static_assert(PointsDerived::ColsAtCompileTime == 6 || PointsDerived::ColsAtCompileTime == Eigen::Dynamic,
                "the kick has six reference points");
  if (points.cols() != 6) {
    return Status::DimensionMismatch;
  }
  if (!isFinite(duration) || !isFinite(speed) || !points.allFinite() || !isFinite(parameters.contact_length) ||
      !(parameters.contact_length > Scalar(0)) || !(parameters.return_cap_fraction > Scalar(0)) ||
      !parameters.segment_stretch.allFinite() || !(parameters.segment_stretch.minCoeff() > Scalar(0))) {
    return Status::InvalidInput;
  }
  if (!(duration > Scalar(0))) {
    return Status::NonPositiveDuration;
  }
  if (!(speed > Scalar(0))) {
    return Status::NonPositiveSpeed;
  }
  Scalar lengths[5];
  for (int i = 0; i < 5; ++i) {
    lengths[i] = (points.col(i + 1) - points.col(i)).norm();
    if (!(lengths[i] > Scalar(0))) {
      return Status::KnotsNotIncreasing;
    }
  }
  const Scalar contact_duration = parameters.contact_length / speed;
  Scalar return_duration = Scalar(4) * lengths[4] / speed;
  const Scalar cap = parameters.return_cap_fraction * duration;
  if (return_duration > cap) {
    return_duration = cap;
  }
  const Scalar rest = duration - contact_duration - return_duration;
  if (!(rest > Scalar(0))) {
    return Status::DurationTooShort;
  }
  const Scalar w0 = sqrt(lengths[0]);
  const Scalar w1 = sqrt(lengths[1]);
  const Scalar w3 = sqrt(lengths[3]);
  const Scalar per_root = rest / (w0 + w1 + w3);
  const Scalar deltas[5] = {per_root * w0, per_root * w1, contact_duration, per_root * w3, return_duration};
  const bool stretched = !(parameters.segment_stretch.array() == Scalar(1)).all();
  Scalar t(0);
  knots(0) = t;
  for (int i = 0; i < 5; ++i) {
    t += parameters.segment_stretch(i) * deltas[i];
    knots(i + 1) = t;
  }
  if (!stretched) {
    knots(5) = duration;  // exactly T, not T up to the round-off of the sum
  }
  for (int i = 0; i < 5; ++i) {
    if (!(knots(i + 1) > knots(i))) {
      return Status::DurationTooShort;  // a segment lost to round-off
    }
  }
  return Status::Ok;
}

/// The infimum of the speeds v for which centripetalKickTiming leaves time for the free segments: below it
/// Δ2 + Δ4 ≥ T. `return_length` = ‖r5 − r4‖.
template <typename Scalar>
Scalar minimumTimingSpeed(Scalar duration, Scalar return_length,
                          const CentripetalTimingParameters<Scalar>& parameters) noexcept {
  // rest(v) = max(T − (λ + 4L)/v, T(1 − c) − λ/v): positive once either branch is.
  const Scalar uncapped = (parameters.contact_length + Scalar(4) * return_length) / duration;
  if (!(parameters.return_cap_fraction < Scalar(1))) {
    return uncapped;
  }
  const Scalar capped = parameters.contact_length / (duration * (Scalar(1) - parameters.return_cap_fraction));
  return capped < uncapped ? capped : uncapped;
}

}  // namespace kickdyn
