// The kick's knot times against the rule written out by hand: Δ2 = (λ1+λ2)/v, Δ4 = min(4‖r5−r4‖/v, cap·T),
// Δ0:Δ1:Δ3 = √ℓ0 : √ℓ1 : √ℓ3 summing to the rest.
#include "kickdyn/trajectory/centripetal_timing.hpp"

#include <catch2/catch.hpp>

#include "support/approx.hpp"

using kickdyn::CentripetalTimingParameters;
using kickdyn::Status;
using kickdyn::test::epsilons;

namespace {
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 6> kickPoints() {
  Eigen::Matrix<Scalar, 3, 6> r;
  r << Scalar(0), Scalar(-0.12), Scalar(-0.01), Scalar(0.1), Scalar(0.12), Scalar(0),  //
      Scalar(-0.1), Scalar(-0.1), Scalar(-0.1), Scalar(-0.1), Scalar(-0.1), Scalar(-0.1),   //
      Scalar(0), Scalar(0.02), Scalar(0.02), Scalar(0.02), Scalar(0.02), Scalar(0);
  return r;
}
}  // namespace

TEMPLATE_TEST_CASE("centripetal kick timing follows the rule", "[timing]", float, double) {
  using Scalar = TestType;
  const auto r = kickPoints<Scalar>().template cast<double>().eval();
  const double l[5] = {(r.col(1) - r.col(0)).norm(), (r.col(2) - r.col(1)).norm(), (r.col(3) - r.col(2)).norm(),
                       (r.col(4) - r.col(3)).norm(), (r.col(5) - r.col(4)).norm()};
  CentripetalTimingParameters<Scalar> parameters;
  parameters.contact_length = Scalar(0.11);
  const double tol = std::is_same<Scalar, float>::value ? 1e-6 : 1e-14;

  SECTION("uncapped when 4L/v is below the cap") {
    const double T = 2.0;
    const double v = 1.0;
    Eigen::Matrix<Scalar, 6, 1> knots;
    REQUIRE(kickdyn::centripetalKickTiming(kickPoints<Scalar>(), Scalar(T), Scalar(v), parameters, knots) ==
            Status::Ok);
    const double d2 = 0.11 / v;
    const double d4 = 4 * l[4] / v;
    const double rest = T - d2 - d4;
    const double sum = std::sqrt(l[0]) + std::sqrt(l[1]) + std::sqrt(l[3]);
    const double expected[6] = {0, rest * std::sqrt(l[0]) / sum, rest * (std::sqrt(l[0]) + std::sqrt(l[1])) / sum,
                                rest * (std::sqrt(l[0]) + std::sqrt(l[1])) / sum + d2, T - d4, T};
    for (int i = 0; i < 6; ++i) {
      CHECK(static_cast<double>(knots(i)) == Approx(expected[i]).margin(tol));
    }
  }
  SECTION("Δ4 capped at T/3 by default, cap disabled by +inf") {
    const double T = 0.9;
    Eigen::Matrix<Scalar, 6, 1> knots;
    REQUIRE(kickdyn::centripetalKickTiming(kickPoints<Scalar>(), Scalar(T), Scalar(1), parameters, knots) ==
            Status::Ok);
    CHECK(static_cast<double>(knots(5) - knots(4)) == Approx(T / 3).margin(tol));
    CHECK(static_cast<double>(knots(3) - knots(2)) == Approx(0.11).margin(tol));
    parameters.return_cap_fraction = std::numeric_limits<Scalar>::infinity();
    REQUIRE(kickdyn::centripetalKickTiming(kickPoints<Scalar>(), Scalar(T), Scalar(1), parameters, knots) ==
            Status::Ok);
    CHECK(static_cast<double>(knots(5) - knots(4)) == Approx(4 * l[4]).margin(tol));
  }
  SECTION("too short, bad numbers, coincident points") {
    Eigen::Matrix<Scalar, 6, 1> knots;
    const auto points = kickPoints<Scalar>();
    CHECK(kickdyn::centripetalKickTiming(points, Scalar(0.3), Scalar(0.5), parameters, knots) ==
          Status::DurationTooShort);
    parameters.return_cap_fraction = std::numeric_limits<Scalar>::infinity();
    // Uncapped, v = 0.5: Δ2 + Δ4 = 0.22 + 8·0.1217 > 0.9.
    CHECK(kickdyn::centripetalKickTiming(points, Scalar(0.9), Scalar(0.5), parameters, knots) ==
          Status::DurationTooShort);
    CHECK(kickdyn::centripetalKickTiming(points, Scalar(0), Scalar(1), parameters, knots) ==
          Status::NonPositiveDuration);
    CHECK(kickdyn::centripetalKickTiming(points, Scalar(1), Scalar(-1), parameters, knots) ==
          Status::NonPositiveSpeed);
    CHECK(kickdyn::centripetalKickTiming(points, std::numeric_limits<Scalar>::quiet_NaN(), Scalar(1), parameters,
                                         knots) == Status::InvalidInput);
    auto repeated = points;
    repeated.col(2) = repeated.col(1);
    CHECK(kickdyn::centripetalKickTiming(repeated, Scalar(5), Scalar(1), parameters, knots) ==
          Status::KnotsNotIncreasing);
  }
  SECTION("stretched segments: each Δi of the rule times its factor, the knots end at their sum") {
    const double T = 0.9;
    const double v = 1.0;
    Eigen::Matrix<Scalar, 6, 1> plain;
    REQUIRE(kickdyn::centripetalKickTiming(kickPoints<Scalar>(), Scalar(T), Scalar(v), parameters, plain) ==
            Status::Ok);
    const double factors[5] = {1.5, 1.25, 1.0, 2.0, 1.1};
    for (int i = 0; i < 5; ++i) parameters.segment_stretch(i) = static_cast<Scalar>(factors[i]);
    Eigen::Matrix<Scalar, 6, 1> knots;
    REQUIRE(kickdyn::centripetalKickTiming(kickPoints<Scalar>(), Scalar(T), Scalar(v), parameters, knots) ==
            Status::Ok);
    double end = 0;
    for (int i = 0; i < 5; ++i) {
      const double rule = static_cast<double>(plain(i + 1) - plain(i));
      CHECK(static_cast<double>(knots(i + 1) - knots(i)) == Approx(factors[i] * rule).margin(tol));
      end += factors[i] * rule;
    }
    CHECK(static_cast<double>(knots(5)) == Approx(end).margin(tol));
    CHECK(static_cast<double>(knots(3) - knots(2)) == Approx(0.11 / v).margin(tol));  // the ball segment kept
    parameters.segment_stretch(3) = Scalar(0);
    CHECK(kickdyn::centripetalKickTiming(kickPoints<Scalar>(), Scalar(T), Scalar(v), parameters, knots) ==
          Status::InvalidInput);
    parameters.segment_stretch(3) = std::numeric_limits<Scalar>::infinity();
    CHECK(kickdyn::centripetalKickTiming(kickPoints<Scalar>(), Scalar(T), Scalar(v), parameters, knots) ==
          Status::InvalidInput);
  }
  SECTION("minimumTimingSpeed is where the rest reaches zero") {
    for (double cap : {1.0 / 3.0, 0.05, 1e30}) {
      parameters.return_cap_fraction = static_cast<Scalar>(cap);
      const Scalar v_min = kickdyn::minimumTimingSpeed(Scalar(0.9), static_cast<Scalar>(l[4]), parameters);
      Eigen::Matrix<Scalar, 6, 1> knots;
      CHECK(kickdyn::centripetalKickTiming(kickPoints<Scalar>(), Scalar(0.9), v_min * Scalar(1.001), parameters,
                                           knots) == Status::Ok);
      CHECK(kickdyn::centripetalKickTiming(kickPoints<Scalar>(), Scalar(0.9), v_min * Scalar(0.999), parameters,
                                           knots) == Status::DurationTooShort);
    }
  }
}
