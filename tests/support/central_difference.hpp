/// @file central_difference.hpp
/// Central finite differences, the independent truth for analytic derivatives.
#pragma once

#include "kickdyn/config.hpp"

namespace kickdyn::test {

/// d f / d x at x by the symmetric quotient (f(x+h) − f(x−h)) / 2h; error O(h²).
template <typename Scalar, typename Function>
auto centralDifference(const Function& f, Scalar x, Scalar h) {
  return ((f(x + h) - f(x - h)) / (Scalar(2) * h)).eval();
}

/// Jacobian of f: R^n → R^m by central differences, column j = ∂f/∂x_j.
template <typename Function, typename Vector>
Eigen::Matrix<typename Vector::Scalar, Eigen::Dynamic, Eigen::Dynamic> centralDifferenceJacobian(
    const Function& f, const Vector& x, typename Vector::Scalar h) {
  using Scalar = typename Vector::Scalar;
  const auto f0 = f(x);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> jacobian(f0.size(), x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    Vector plus = x;
    Vector minus = x;
    plus(j) += h;
    minus(j) -= h;
    jacobian.col(j) = (f(plus) - f(minus)) / (Scalar(2) * h);
  }
  return jacobian;
}

}  // namespace kickdyn::test
