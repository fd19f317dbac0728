/// @file approx.hpp
/// Shared numeric helpers for tests: an Eigen approximate-equality matcher and tolerances by scalar type.
#pragma once

#include <catch2/catch.hpp>

#include "kickdyn/config.hpp"

#include <sstream>
#include <string>

namespace kickdyn::test {

/// Matches when ‖actual − expected‖∞ ≤ absolute + relative·‖expected‖∞ (and sizes agree).
template <typename Expected>
class IsApproxMatcher : public Catch::MatcherBase<Expected> {
 public:
  using Real = typename Expected::RealScalar;
  IsApproxMatcher(const Expected& expected, Real absolute, Real relative)
      : expected_(expected), absolute_(absolute), relative_(relative) {}

  bool match(const Expected& actual) const override {
    if (actual.rows() != expected_.rows() || actual.cols() != expected_.cols()) {
      return false;
    }
    if (actual.size() == 0) {
      return true;
    }
    const Real error = (actual - expected_).cwiseAbs().maxCoeff();
    return error <= absolute_ + relative_ * expected_.cwiseAbs().maxCoeff();
  }

  std::string describe() const override {
    std::ostringstream out;
    out << "is approx (abs " << absolute_ << ", rel " << relative_ << ")\n" << expected_;
    return out.str();
  }

 private:
  Expected expected_;
  Real absolute_;
  Real relative_;
};

template <typename Derived>
auto IsApprox(const Eigen::MatrixBase<Derived>& expected, typename Derived::RealScalar absolute,
              typename Derived::RealScalar relative = 0) {
  using Plain = typename Derived::PlainObject;
  return IsApproxMatcher<Plain>(expected.eval(), absolute, relative);
}

/// A tolerance that scales with the scalar's precision: k · machine epsilon.
template <typename Scalar>
Scalar epsilons(double k) {
  return static_cast<Scalar>(k * static_cast<double>(Eigen::NumTraits<Scalar>::epsilon()));
}

}  // namespace kickdyn::test
