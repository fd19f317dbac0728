/// @file support_polygon.hpp
/// A small convex polygon (at most kCapacity corners) in the support-sole plane and the signed distance of a point
/// from its boundary: positive inside, negative outside [m]. Used by the kick engine's balance check.
#pragma once

#include "kickdyn/config.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>

namespace kickdyn {

template <typename Scalar, std::size_t kCapacity = 48>
class SupportPolygon {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  /// The convex hull of `points` (Andrew's monotone chain), counter-clockwise. Allocation-free.
  template <std::size_t kCount>
  static SupportPolygon convexHull(std::array<Vector2, kCount> points) noexcept {
    static_assert(kCount + 1 <= kCapacity, "the hull buffer is too small");
    std::sort(points.begin(), points.end(), [](const Vector2& a, const Vector2& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    SupportPolygon hull;
    std::size_t k = 0;
    for (std::size_t i = 0; i < kCount; ++i) {  // lower hull
      while (k >= 2 && cross(hull.corners_[k - 2], hull.corners_[k - 1], points[i]) <= Scalar(0)) {
        --k;
      }
      hull.corners_[k++] = points[i];
    }
    const std::size_t lower = k + 1;
    for (std::size_t i = kCount - 1; i-- > 0;) {  // upper hull
      while (k >= lower && cross(hull.corners_[k - 2], hull.corners_[k - 1], points[i]) <= Scalar(0)) {
        --k;
      }
      hull.corners_[k++] = points[i];
    }
    hull.size_ = k - 1;  // the last point repeats the first
    return hull;
  }

  /// min over the edges of the distance to the edge's line, signed positive on the inner side.
  Scalar signedDistance(const Vector2& point) const noexcept {
    Scalar distance = std::numeric_limits<Scalar>::infinity();
    for (std::size_t i = 0; i < size_; ++i) {
      const Vector2& a = corners_[i];
      const Vector2& b = corners_[(i + 1) % size_];
      const Vector2 edge = b - a;
      const Scalar length = edge.norm();
      if (length > Scalar(0)) {
        distance = std::min(distance, (edge.x() * (point.y() - a.y()) - edge.y() * (point.x() - a.x())) / length);
      }
    }
    return distance;
  }

  std::size_t size() const noexcept { return size_; }
  const Vector2& corner(std::size_t i) const noexcept { return corners_[i]; }

 private:
  static Scalar cross(const Vector2& o, const Vector2& a, const Vector2& b) noexcept {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  }

  std::array<Vector2, kCapacity> corners_{};
  std::size_t size_ = 0;
};

}  // namespace kickdyn
