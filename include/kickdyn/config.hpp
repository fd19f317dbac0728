/// @file config.hpp
/// The one place kickdyn includes Eigen, plus the library's version and its precondition macro.
///
/// A user may define Eigen plugin macros (EIGEN_MATRIXBASE_PLUGIN, ...) or EIGEN_RUNTIME_NO_MALLOC before the first
/// kickdyn include; nothing here defines or changes any EIGEN_* macro, and no header sets architecture flags.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>
#include <limits>
#include <type_traits>

#define KICKDYN_VERSION_MAJOR 0
#define KICKDYN_VERSION_MINOR 1
#define KICKDYN_VERSION_PATCH 0

#if !EIGEN_VERSION_AT_LEAST(3, 4, 0)
#error "kickdyn needs Eigen 3.4 or newer"
#endif

/// Debug-only check of a programming error (wrong sizes, indices). Release builds compile it away; bad *data*
/// (NaN, unreachable targets, ...) is never checked this way but answered with a kickdyn::Status.
#ifndef KICKDYN_ASSERT
#include <cassert>
#define KICKDYN_ASSERT(condition) assert(condition)
#endif

namespace kickdyn {

/// Scalar(x) for literals, so float builds stay clean under -Wconversion.
template <typename Scalar, typename T>
constexpr Scalar scalar(T value) noexcept {
  return static_cast<Scalar>(value);
}

/// True when every coefficient is finite (no NaN, no Inf).
template <typename Derived>
bool allFinite(const Eigen::DenseBase<Derived>& values) noexcept {
  return values.allFinite();
}

/// True when a scalar is finite. Written without std::isfinite so that Eigen::AutoDiffScalar works too.
template <typename Scalar>
bool isFinite(const Scalar& value) noexcept {
  using std::abs;
  return value == value && abs(value) <= std::numeric_limits<typename Eigen::NumTraits<Scalar>::Real>::max();
}

}  // namespace kickdyn
