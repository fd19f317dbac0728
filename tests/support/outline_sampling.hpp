/// @file outline_sampling.hpp
/// Brute-force truth for the polygon-distance code (kick/foot_clearance.hpp): a closed outline sampled densely
/// along its edges, the winding-number inside test and the smallest distance between sample sets.
///
/// Frames and units: whatever the outline is given in (the tests use the support-sole frame), [m]. Outlines are
/// closed (the last vertex joins the first) and given as any indexable container of Eigen::Vector2d.
#pragma once

#include "kickdyn/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace kickdyn::test {

/// Points along every edge of `outline` + `shift`, at most `spacing` apart (each vertex included).
template <typename Outline>
std::vector<Eigen::Vector2d> sampleOutline(const Outline& outline, const Eigen::Vector2d& shift, double spacing) {
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector2d p = outline[i] + shift;
    const Eigen::Vector2d q = outline[(i + 1) % outline.size()] + shift;
    const int steps = std::max(1, static_cast<int>(std::ceil((q - p).norm() / spacing)));
    for (int k = 0; k < steps; ++k) points.push_back(p + (q - p) * (k / static_cast<double>(steps)));
  }
  return points;
}

/// Whether `point` lies inside `outline` + `shift`: the winding number (sum of the edges' turning angles seen from
/// the point) is ±1 inside, 0 outside.
template <typename Outline>
bool insideOutline(const Eigen::Vector2d& point, const Outline& outline, const Eigen::Vector2d& shift) {
  double angle = 0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const Eigen::Vector2d u = outline[i] + shift - point;
    const Eigen::Vector2d v = outline[(i + 1) % outline.size()] + shift - point;
    angle += std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
  }
  return std::abs(angle) > 3.14159;
}

/// The smallest distance from `point` to any of `samples` (+∞ for none).
/// The smallest squared distance in plain doubles, one square root at the end (the root is monotonic: the same
/// result to the bit as the smallest norm()): the engine's brute-force clearance takes about 10⁹ sample pairs, which
/// this form runs 4× faster than norm() per pair in the sanitizer build (clang -O1, ASan + UBSan).
inline double nearestSampleDistance(const Eigen::Vector2d& point, const std::vector<Eigen::Vector2d>& samples) {
  double best_squared = std::numeric_limits<double>::infinity();
  for (const auto& sample : samples) {
    const double dx = sample.x() - point.x();
    const double dy = sample.y() - point.y();
    best_squared = std::min(best_squared, dx * dx + dy * dy);
  }
  return std::sqrt(best_squared);
}

/// Brute-force distance of the outlines a + offset and b, both sampled `spacing` apart: the smallest distance between
/// the two sample sets; `overlap` says whether a sample of one lies inside the other.
template <typename OutlineA, typename OutlineB>
double sampledOutlineDistance(const OutlineA& a, const Eigen::Vector2d& offset, const OutlineB& b, double spacing,
                              bool& overlap) {
  const auto pa = sampleOutline(a, offset, spacing);
  const auto pb = sampleOutline(b, Eigen::Vector2d::Zero(), spacing);
  overlap = false;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : pa) {
    overlap = overlap || insideOutline(p, b, Eigen::Vector2d::Zero());
    best = std::min(best, nearestSampleDistance(p, pb));
  }
  for (const auto& q : pb) overlap = overlap || insideOutline(q, a, offset);
  return best;
}

}  // namespace kickdyn::test
