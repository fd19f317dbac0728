/// @file nao_kick_geometry.hpp
/// Default kick geometry of the NAO H25 (V4/V5/V6 leg dimensions are identical) for a right-foot kick in a typical
/// one-leg kick stance; the left foot is its mirror (KickGeometry::mirrored()). kickGeometry() follows the paper's
/// choices (the trajectory's default); engineKickGeometry() is the kick engine's, with a wider support-leg margin,
/// a shorter ball segment for the engine's foot-collision and joint-limit checks and the sole outline's front as
/// the contact contour.
///
/// Frame: the support (left) foot's sole frame, x forward, y left, z up, SI units. Sources (see docs/trajectory.md):
/// - Aldebaran "H25 – Links": HipOffsetY 50 mm (hips 100 mm apart), ThighLength 100 mm, TibiaLength 102.9 mm,
///   FootHeight 45.19 mm (ankle to sole); B-Human robotDimensions.cfg uses the same numbers.
/// - SPL rules (current ball since 2016): ball diameter 100 mm.
/// - The engine's contact contour (rightSoleFrontContour(), engineKickGeometry()'s since 2026-12-15) is the front of
///   the sole outline of nao_feet.hpp (B-Human 2025 `soleShape`, front edge 99.4 mm; BH25 robotDimensions'
///   soleToFrontEdgeLength 100 mm), so that the foot that meets the ball is the foot of the support polygon, the
///   foot-clearance check and the simulated scene. B-Human code release 2013, Config/footFrontContour.cfg: 11
///   measured points of the right foot's front edge (the paper's contour, rightFootFrontContour()), the same shape
///   4–6 mm further forward (front at 104.2 mm; docs/trajectory.md section 8). Both are approximated by one cubic
///   Bezier with vertical (here: x-parallel) end tangents and the inner control points by least squares, as B-Human
///   describes it; the fits are kickdyn's own (tests/test_nao_kick_geometry.cpp recomputes them).
/// Numbers marked [D] are kickdyn's choices derived from those, not measured.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/kick/kick_geometry.hpp"

namespace kickdyn {
namespace nao {

/// The right foot's front contour as B-Human measured it in 2013 (the paper's), in its sole frame [m]; the
/// trajectory's default (kickGeometry()); the engine's is rightSoleFrontContour() since 2026-12-15 (4–6 mm further
/// back). Ends = first and last measured point; inner control points share the ends' y (tangents parallel to x at
/// both ends); their x by linear least squares at the parameters where the Bezier's y (which depends on t only)
/// equals each measured y. Residual in x: RMS 1.185 mm, max 1.861 mm; orthogonal distance of the points to the
/// curve: RMS 0.842 mm, max 1.692 mm.
template <typename Scalar>
CubicBezier<Scalar, 2> rightFootFrontContour() {
  Eigen::Matrix<Scalar, 2, 4> points;
  points << Scalar(0.064716), Scalar(0.13065574005936492), Scalar(0.11047238354017691), Scalar(0.053394),  //
      Scalar(0.038435), Scalar(0.038435), Scalar(-0.048199), Scalar(-0.048199);
  return CubicBezier<Scalar, 2>(points);
}

/// The front of the right sole outline (soleOutline(Side::Right), nao_feet.hpp) as one cubic Bezier in its sole
/// frame [m]: ends = the outline's inner extreme (57.70, 38.77) mm and outer extreme (49.91, −48.18) mm, where the
/// outline runs parallel to x; the inner control points' x by linear least squares over the ten outline points
/// from the one end to the other (the same method as rightFootFrontContour()). Residual in x: RMS 1.104 mm, max
/// 2.050 mm; orthogonal distance of the points to the curve: RMS 0.685 mm, max 1.205 mm (the curve bulges up to
/// 2.0 mm beyond the polygon's chords, as the rounded foot does beyond its polygon). The contact normal at 50°
/// sits at (89.3, 29.0) mm, 3.0 mm from the outline's vertex (87.65, 31.48) mm.
template <typename Scalar>
CubicBezier<Scalar, 2> rightSoleFrontContour() {
  Eigen::Matrix<Scalar, 2, 4> points;
  points << Scalar(0.0577), Scalar(0.12538550479443568), Scalar(0.10802714475907122), Scalar(0.04991),  //
      Scalar(0.03877), Scalar(0.03877), Scalar(-0.04818), Scalar(-0.04818);
  return CubicBezier<Scalar, 2>(points);
}

/// Thigh + tibia [m] (Aldebaran H25 links).
inline constexpr double kLegLength = 0.100 + 0.1029;
/// Ankle to sole [m] (Aldebaran H25 links, V3.3+).
inline constexpr double kFootHeight = 0.04519;
/// Lateral distance of the hip joints [m] (2 × HipOffsetY).
inline constexpr double kHipDistance = 0.100;
/// SPL ball diameter [m] (since 2016).
inline constexpr double kBallDiameter = 0.100;

/// NAO kick geometry for the right foot kicking, the left leg supporting.
template <typename Scalar>
KickGeometry<Scalar> kickGeometry() {
  using Vector3 = typename KickGeometry<Scalar>::Vector3;
  // [D] Kick stance: hips 0.20 m above the sole (support knee bent; 0.248 m when stretched), the support hip
  // above the support sole origin, the kick hip kHipDistance to the right of it; both feet flat, parallel.
  const Scalar hip_height = Scalar(0.20);
  KickGeometry<Scalar> geometry;
  geometry.support_hip = Vector3(Scalar(0), Scalar(0), hip_height);
  geometry.kick_hip = Vector3(Scalar(0), static_cast<Scalar>(-kHipDistance), hip_height);
  // [D] Sole origin within 0.24 m of the hip: the stretched leg reaches kLegLength + kFootHeight = 0.248 m.
  geometry.max_reach = Scalar(0.24);
  // [D] s1 and s2 stay 1 cm inside that reach (0.23 m): in the strike plane 2 cm up, within 0.135 m of the kick hip.
  geometry.reach_margin = Scalar(0.01);
  // [D] r: s1, s2 at most 0.16 m from the support hip (the reach disc above is usually the tighter bound).
  geometry.strike_radius = Scalar(0.16);
  // [D] Foot lifted 2 cm while striking: its front edge (up to ~45 mm) then meets the ball (radius 50 mm) below
  // its equator without scraping the ground.
  geometry.strike_plane_height = Scalar(0.02);
  // [D] The kick-foot origin stays 6 cm lateral of the support hip: its inner sole edge (38.8 mm) keeps ~2 cm
  // from the support leg's vertical line.
  geometry.support_leg_margin = Scalar(0.06);
  // λ1 + λ2 = 0.11 m, a little more than one ball diameter (Wenk & Röfer 2014, Sect. 2); λ1 = ball radius + 1 cm of
  // approach.
  geometry.lambda1 = Scalar(0.06);
  geometry.lambda2 = Scalar(0.05);
  geometry.start = Vector3(Scalar(0), static_cast<Scalar>(-kHipDistance), Scalar(0));
  geometry.end = geometry.start;
  geometry.foot_contour = rightFootFrontContour<Scalar>();
  geometry.return_cap_fraction = Scalar(1) / Scalar(3);
  // [D] The kick sole's outline keeps 5 mm from the support sole's while the kick-foot origin is below the ankle
  // height (FootHeight): the foot bodies are below their ankles, so a lower kick foot can hit the support foot.
  geometry.foot_clearance = Scalar(0.005);
  geometry.foot_clearance_height = static_cast<Scalar>(kFootHeight);
  return geometry;
}

/// The geometry KickEngine uses by default (KickEngineConfig::geometry): kickGeometry() with the two numbers that
/// let inward kicks pass the engine's foot-collision and joint-limit checks (docs/engine.md, "Directions") and the
/// sole outline's front as the contact contour.
template <typename Scalar>
KickGeometry<Scalar> engineKickGeometry() {
  KickGeometry<Scalar> geometry = kickGeometry<Scalar>();
  // [D] The kick-foot origin stays 85 mm lateral of the support hip (above the support sole origin) on the whole
  // kick line: both inner sole edges are 38.8 mm from their origins, so the soles keep the 5 mm foot clearance
  // beside each other with 2.5 mm left for the spline's swing past s1/s2 (an inward kick's follow-through); with
  // 6 cm the follow-through of every inward kick ran through the support sole.
  geometry.support_leg_margin = Scalar(0.085);
  // [D] The sole outline's front, not the paper's 2013 contour: the ball meets the foot of the support polygon and
  // of the foot-clearance check (in MuJoCo the mean 50° / 80° direction error −14.8° / −5.2° → −9.9° / +2.6°,
  // docs/simulation.md, "the sole outline's front as the contact contour").
  geometry.foot_contour = rightSoleFrontContour<Scalar>();
  // [D] λ2 = 0.02 m: b puts the contact point on the ball's centre, so the foot touches the ball at λ = −0.05 m and
  // the ball (≈ 1.3 v after the impact, kick_strength.hpp) leaves it at once; 7 cm at v past the touch are ample.
  // Wenk & Röfer's "a little more than one ball diameter" (0.11 m for this ball) runs an inward kick's ball segment
  // too far sideways for the strip between the support foot and the kick ankle's roll limit.
  geometry.lambda2 = Scalar(0.02);
  return geometry;
}

}  // namespace nao
}  // namespace kickdyn
