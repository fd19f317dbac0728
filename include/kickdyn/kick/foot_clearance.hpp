/// @file foot_clearance.hpp
/// How close the kick foot's sole outline comes to the support foot's along a kick-foot trajectory: the signed
/// distance of two polygons (positive apart, negative overlapping) and its minimum over the low part of the curve;
/// and the signed distance of a disc (the ball) to a sole outline.
///
/// Frame: the support-foot sole frame (x forward, y left, z up), SI units. Both outlines are given in their own sole
/// frames; the kick foot keeps the support foot's orientation (as on KickFootTrajectory), so its outline is only
/// translated by the curve's x, y. Outlines are closed polygons (the last point connects to the first), any
/// orientation, not necessarily convex. noexcept, no allocation.
#pragma once

#include "kickdyn/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace kickdyn {

namespace detail {

/// Distance of point p to the segment a–b.
template <typename Scalar>
Scalar pointSegmentDistance(const Eigen::Matrix<Scalar, 2, 1>& p, const Eigen::Matrix<Scalar, 2, 1>& a,
                            const Eigen::Matrix<Scalar, 2, 1>& b) noexcept {
  const Eigen::Matrix<Scalar, 2, 1> ab = b - a;
  const Scalar length_squared = ab.squaredNorm();
  Scalar s = length_squared > Scalar(0) ? (p - a).dot(ab) / length_squared : Scalar(0);
  s = std::min(Scalar(1), std::max(Scalar(0), s));
  return (p - (a + s * ab)).norm();
}

/// Twice the signed area of the triangle a, b, c (> 0 counter-clockwise).
template <typename Scalar>
Scalar cross(const Eigen::Matrix<Scalar, 2, 1>& a, const Eigen::Matrix<Scalar, 2, 1>& b,
             const Eigen::Matrix<Scalar, 2, 1>& c) noexcept {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// Segments p1–p2 and q1–q2 cross or touch.
template <typename Scalar>
bool segmentsIntersect(const Eigen::Matrix<Scalar, 2, 1>& p1, const Eigen::Matrix<Scalar, 2, 1>& p2,
                       const Eigen::Matrix<Scalar, 2, 1>& q1, const Eigen::Matrix<Scalar, 2, 1>& q2) noexcept {
  const Scalar d1 = cross(q1, q2, p1);
  const Scalar d2 = cross(q1, q2, p2);
  const Scalar d3 = cross(p1, p2, q1);
  const Scalar d4 = cross(p1, p2, q2);
  return ((d1 > Scalar(0)) != (d2 > Scalar(0)) || d1 == Scalar(0) || d2 == Scalar(0)) &&
         ((d3 > Scalar(0)) != (d4 > Scalar(0)) || d3 == Scalar(0) || d4 == Scalar(0));
}

/// p inside the closed polygon (even-odd rule).
template <typename Scalar, std::size_t N>
bool insidePolygon(const Eigen::Matrix<Scalar, 2, 1>& p,
                   const std::array<Eigen::Matrix<Scalar, 2, 1>, N>& polygon) noexcept {
  bool inside = false;
  for (std::size_t i = 0, j = N - 1; i < N; j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

/// Distance of p to the polygon's boundary.
template <typename Scalar, std::size_t N>
Scalar boundaryDistance(const Eigen::Matrix<Scalar, 2, 1>& p,
                        const std::array<Eigen::Matrix<Scalar, 2, 1>, N>& polygon) noexcept {
  Scalar best = std::numeric_limits<Scalar>::infinity();
  for (std::size_t i = 0, j = N - 1; i < N; j = i++) {
    best = std::min(best, pointSegmentDistance(p, polygon[j], polygon[i]));
  }
  return best;
}

}  // namespace detail

/// Signed distance between the polygons a + offset and b: the smallest distance of their boundaries when they are
/// apart (> 0); when they overlap, minus the deepest vertex of one inside the other (its distance to the other's
/// boundary), or 0 when their edges cross without a vertex inside.
template <typename Scalar, std::size_t N, std::size_t M>
Scalar signedPolygonDistance(const std::array<Eigen::Matrix<Scalar, 2, 1>, N>& a,
                             const Eigen::Matrix<Scalar, 2, 1>& offset,
                             const std::array<Eigen::Matrix<Scalar, 2, 1>, M>& b) noexcept {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  std::array<Vector2, N> moved;
  for (std::size_t i = 0; i < N; ++i) {
    moved[i] = a[i] + offset;
  }
  Scalar depth(0);
  bool overlap = false;
  for (std::size_t i = 0; i < N; ++i) {
    if (detail::insidePolygon(moved[i], b)) {
      overlap = true;
      depth = std::max(depth, detail::boundaryDistance(moved[i], b));
    }
  }
  for (std::size_t i = 0; i < M; ++i) {
    if (detail::insidePolygon(b[i], moved)) {
      overlap = true;
      depth = std::max(depth, detail::boundaryDistance(b[i], moved));
    }
  }
  Scalar distance = std::numeric_limits<Scalar>::infinity();
  for (std::size_t i = 0, j = N - 1; i < N; j = i++) {
    for (std::size_t k = 0, l = M - 1; k < M; l = k++) {
      if (detail::segmentsIntersect(moved[j], moved[i], b[l], b[k])) {
        overlap = true;
      }
      distance = std::min({distance, detail::pointSegmentDistance(moved[i], b[l], b[k]),
                           detail::pointSegmentDistance(b[k], moved[j], moved[i])});
    }
  }
  return overlap ? -depth : distance;
}

/// Signed distance of the disc of `radius` around `centre` to the polygon + offset: the distance of the centre to
/// the polygon's boundary minus the radius when the centre is outside (> 0: apart, ≤ 0: the disc touches or
/// overlaps), minus (that distance + the radius) when the centre is inside. Used for the ball (its horizontal
/// cross-section at the equator) against a sole outline.
template <typename Scalar, std::size_t N>
Scalar signedDiscPolygonDistance(const Eigen::Matrix<Scalar, 2, 1>& centre, Scalar radius,
                                 const std::array<Eigen::Matrix<Scalar, 2, 1>, N>& polygon,
                                 const Eigen::Matrix<Scalar, 2, 1>& offset) noexcept {
  const Eigen::Matrix<Scalar, 2, 1> local = centre - offset;
  const Scalar boundary = detail::boundaryDistance(local, polygon);
  return detail::insidePolygon(local, polygon) ? -boundary - radius : boundary - radius;
}

/// The closest approach of the kick sole to the support sole along a curve.
template <typename Scalar>
struct FootClearance {
  Scalar distance = std::numeric_limits<Scalar>::infinity();  ///< smallest signed distance [m] (+∞: never low)
  Scalar time = Scalar(0);                                     ///< when [s]
  Eigen::Matrix<Scalar, 3, 1> position = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< kick-foot origin then [m]
};

/// Samples `trajectory` (anything with duration() and evaluate(t, p, v, a), e.g. KickFootTrajectory) at `samples` + 1
/// equally spaced times and returns the smallest signed distance of `kick_outline` (translated by the sample's x, y)
/// to `support_outline` over the samples whose height z is below `low_height`: higher up the kick sole passes above
/// the support foot.
template <typename Scalar, typename Trajectory, std::size_t N, std::size_t M>
FootClearance<Scalar> kickFootClearance(const Trajectory& trajectory,
                                        const std::array<Eigen::Matrix<Scalar, 2, 1>, N>& kick_outline,
                                        const std::array<Eigen::Matrix<Scalar, 2, 1>, M>& support_outline,
                                        Scalar low_height, int samples) noexcept {
  FootClearance<Scalar> result;
  Eigen::Matrix<Scalar, 3, 1> position, velocity, acceleration;
  for (int i = 0; i <= samples; ++i) {
    const Scalar t = trajectory.duration() * static_cast<Scalar>(i) / static_cast<Scalar>(samples);
    trajectory.evaluate(t, position, velocity, acceleration);
    if (!(position.z() < low_height)) {
      continue;
    }
    const Scalar distance =
        signedPolygonDistance(kick_outline, Eigen::Matrix<Scalar, 2, 1>(position.template head<2>()), support_outline);
    if (distance < result.distance) {
      result.distance = distance;
      result.time = t;
      result.position = position;
    }
  }
  return result;
}

}  // namespace kickdyn
