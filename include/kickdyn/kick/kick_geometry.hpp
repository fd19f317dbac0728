/// @file kick_geometry.hpp
/// The robot-specific, per-robot-constant description of the kick (Wenk & Röfer 2014, Sect. 2 and Fig. 1b),
/// written once for a RIGHT kick foot (left leg supporting) and mirrored (y → −y) for the left foot.
///
/// Frame: the support-foot sole frame (x forward, y left, z up), SI units. The foot contour is in the kick-foot
/// sole frame, whose axes stay parallel to the support foot's during the whole kick (constant foot orientation).
/// Reach: every point B(t) of the kick-foot origin's path must satisfy ‖B(t) − kick_hip‖ ≤ max_reach.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/kick/kick_request.hpp"
#include "kickdyn/trajectory/bezier.hpp"
#include "kickdyn/trajectory/centripetal_timing.hpp"

#include <stdexcept>
#include <string>

namespace kickdyn {

template <typename Scalar>
struct KickGeometry {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  Vector3 support_hip = Vector3::Zero();  ///< pelvis (hip) joint of the support leg, p [m]; its x, y centre the circle
  Vector3 kick_hip = Vector3::Zero();     ///< hip joint of the kick leg: centre of the reach sphere [m]
  Scalar max_reach = Scalar(0);           ///< d_max [m]
  /// s1 and s2 are pulled in along the kick line to stay this far inside max_reach, so the curve through them can
  /// stay reachable (the circle of radius r alone cannot guarantee it when the hips are apart) [m].
  Scalar reach_margin = Scalar(0);
  Scalar strike_radius = Scalar(0);       ///< r: radius of the strike/swing circle around the support hip [m]
  /// The strike circle's centre relative to the support hip's x, y (zero in Fig. 1b; KickEngine moves it along the
  /// kick direction for a shorter wind-up). The support-leg margin stays measured from the support hip [m].
  Vector2 strike_centre_shift = Vector2::Zero();
  Scalar strike_plane_height = Scalar(0); ///< z of r1 … r4 (the plane of s1, s2 and the ball segment) [m]
  /// The swing point s2 (and the strike-out point s1) are pulled back along the kick line until the kick-foot
  /// origin is at least this far from the support hip laterally (towards the kick-foot side) [m].
  Scalar support_leg_margin = Scalar(0);
  Scalar lambda1 = Scalar(0);  ///< λ1: ball segment starts λ1 before the ball reference point b [m]
  Scalar lambda2 = Scalar(0);  ///< λ2: and ends λ2 after it [m]
  Vector3 start = Vector3::Zero();  ///< r0, kick-foot origin at t = 0 [m]
  Vector3 end = Vector3::Zero();    ///< r5, kick-foot origin at t = T [m]
  CubicBezier<Scalar, 2> foot_contour;  ///< front contour of the kick foot, kick-foot sole frame [m]
  /// Cap of the return duration Δ4 as a fraction of T (+∞: no cap); see centripetal_timing.hpp.
  Scalar return_cap_fraction = Scalar(1) / Scalar(3);
  /// Shortest allowed distance between consecutive reference points on the kick line (keeps knots apart) [m].
  Scalar min_segment_length = Scalar(0.005);
  /// The kick sole's outline must keep this distance from the support sole's outline (foot_clearance.hpp) ...
  Scalar foot_clearance = Scalar(0);
  /// ... wherever the kick-foot origin is lower than this (higher up it passes above the support foot) [m].
  Scalar foot_clearance_height = Scalar(0);

  /// +1 when the support leg is on the +y side of the kick foot (right foot kicking), −1 for the left foot.
  static Scalar inwardSign(KickFoot foot) noexcept { return foot == KickFoot::Right ? Scalar(1) : Scalar(-1); }

  /// This description (of a right-foot kick) mirrored for the left foot: y → −y everywhere.
  KickGeometry mirrored() const {
    KickGeometry result = *this;
    const Vector3 flip3(Scalar(1), Scalar(-1), Scalar(1));
    result.support_hip = support_hip.cwiseProduct(flip3);
    result.kick_hip = kick_hip.cwiseProduct(flip3);
    result.strike_centre_shift.y() = -strike_centre_shift.y();
    result.start = start.cwiseProduct(flip3);
    result.end = end.cwiseProduct(flip3);
    result.foot_contour = foot_contour.scaled(Vector2(Scalar(1), Scalar(-1)));
    return result;
  }

  /// The geometry for `foot`: itself for the right foot, mirrored() for the left.
  KickGeometry forFoot(KickFoot foot) const { return foot == KickFoot::Right ? *this : mirrored(); }

  CentripetalTimingParameters<Scalar> timing() const noexcept {
    CentripetalTimingParameters<Scalar> parameters;
    parameters.contact_length = lambda1 + lambda2;
    parameters.return_cap_fraction = return_cap_fraction;
    return parameters;
  }

  /// The numbers build() relies on are finite and positive where they must be (validate() says which is not).
  bool plausible() const noexcept {
    return support_hip.allFinite() && kick_hip.allFinite() && start.allFinite() && end.allFinite() &&
           strike_centre_shift.allFinite() &&
           foot_contour.controlPoints().allFinite() && max_reach > Scalar(0) && isFinite(max_reach) &&
           strike_radius > Scalar(0) && isFinite(strike_radius) && isFinite(strike_plane_height) &&
           reach_margin >= Scalar(0) && reach_margin < max_reach && support_leg_margin >= Scalar(0) &&
           isFinite(support_leg_margin) && lambda1 >= Scalar(0) && lambda2 >= Scalar(0) &&
           lambda1 + lambda2 > Scalar(0) && isFinite(lambda1 + lambda2) && return_cap_fraction > Scalar(0) &&
           min_segment_length > Scalar(0) && isFinite(min_segment_length) && foot_clearance >= Scalar(0) &&
           isFinite(foot_clearance) && isFinite(foot_clearance_height);
  }

  /// Configuration check; throws std::invalid_argument naming the first bad value.
  void validate() const {
    auto require = [](bool ok, const char* what) {
      if (!ok) {
        throw std::invalid_argument(std::string("KickGeometry: ") + what);
      }
    };
    require(support_hip.allFinite() && kick_hip.allFinite() && start.allFinite() && end.allFinite() &&
                foot_contour.controlPoints().allFinite() && strike_centre_shift.allFinite(),
            "support_hip, kick_hip, start, end, strike_centre_shift and foot_contour must be finite");
    require(max_reach > Scalar(0) && isFinite(max_reach), "max_reach must be positive and finite");
    require(reach_margin >= Scalar(0) && reach_margin < max_reach, "reach_margin must be in [0, max_reach)");
    require(strike_radius > Scalar(0) && isFinite(strike_radius), "strike_radius must be positive and finite");
    require(isFinite(strike_plane_height), "strike_plane_height must be finite");
    require(support_leg_margin >= Scalar(0) && isFinite(support_leg_margin), "support_leg_margin must be >= 0");
    require(lambda1 >= Scalar(0) && lambda2 >= Scalar(0) && lambda1 + lambda2 > Scalar(0) && isFinite(lambda1) &&
                isFinite(lambda2),
            "lambda1, lambda2 must be >= 0 with a positive sum");
    require(return_cap_fraction > Scalar(0), "return_cap_fraction must be positive (+inf: no cap)");
    require(min_segment_length > Scalar(0) && isFinite(min_segment_length), "min_segment_length must be positive");
    require(foot_clearance >= Scalar(0) && isFinite(foot_clearance), "foot_clearance must be >= 0 and finite");
    require(isFinite(foot_clearance_height), "foot_clearance_height must be finite");
    require((start - kick_hip).norm() <= max_reach, "start is beyond max_reach of kick_hip");
    require((end - kick_hip).norm() <= max_reach, "end is beyond max_reach of kick_hip");
  }

  template <typename NewScalar>
  KickGeometry<NewScalar> cast() const {
    KickGeometry<NewScalar> result;
    result.support_hip = support_hip.template cast<NewScalar>();
    result.kick_hip = kick_hip.template cast<NewScalar>();
    result.max_reach = static_cast<NewScalar>(max_reach);
    result.reach_margin = static_cast<NewScalar>(reach_margin);
    result.strike_radius = static_cast<NewScalar>(strike_radius);
    result.strike_centre_shift = strike_centre_shift.template cast<NewScalar>();
    result.strike_plane_height = static_cast<NewScalar>(strike_plane_height);
    result.support_leg_margin = static_cast<NewScalar>(support_leg_margin);
    result.lambda1 = static_cast<NewScalar>(lambda1);
    result.lambda2 = static_cast<NewScalar>(lambda2);
    result.start = start.template cast<NewScalar>();
    result.end = end.template cast<NewScalar>();
    result.foot_contour = foot_contour.template cast<NewScalar>();
    result.return_cap_fraction = static_cast<NewScalar>(return_cap_fraction);
    result.min_segment_length = static_cast<NewScalar>(min_segment_length);
    result.foot_clearance = static_cast<NewScalar>(foot_clearance);
    result.foot_clearance_height = static_cast<NewScalar>(foot_clearance_height);
    return result;
  }
};

}  // namespace kickdyn
