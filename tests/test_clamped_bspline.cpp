// Clamped cubic B-spline interpolation against independent truth: a dense piecewise-polynomial solve of the C²
// interpolation conditions, Eigen's unsupported Spline module evaluating our de Boor points, central differences.
#include "kickdyn/trajectory/clamped_bspline.hpp"

#include <catch2/catch.hpp>
#include <unsupported/Eigen/Splines>

#include "support/approx.hpp"
#include "support/central_difference.hpp"

#include <random>

using kickdyn::ClampedCubicBSpline;
using kickdyn::Status;
using kickdyn::test::epsilons;
using kickdyn::test::IsApprox;

namespace {

// Six kick-like points in metres and increasing times in seconds.
template <typename Scalar>
void kickLikeData(Eigen::Matrix<Scalar, 6, 1>& times, Eigen::Matrix<Scalar, 3, 6>& points) {
  times << Scalar(0), Scalar(0.21), Scalar(0.4), Scalar(0.51), Scalar(0.6), Scalar(0.9);
  points << Scalar(0), Scalar(-0.116), Scalar(-0.016), Scalar(0.094), Scalar(0.116), Scalar(0),  //
      Scalar(-0.1), Scalar(-0.103), Scalar(-0.103), Scalar(-0.103), Scalar(-0.103), Scalar(-0.1),      //
      Scalar(0), Scalar(0.02), Scalar(0.02), Scalar(0.02), Scalar(0.02), Scalar(0);
}

// The unique C² piecewise cubic with zero end velocity, solved densely: per span i the coefficients of
// p_i(τ) = a0 + a1 τ + a2 τ² + a3 τ³, τ = t − t_i; conditions: both ends interpolate, C¹ and C² at interior
// times, p′(t0) = p′(tn) = 0. Returns 4n × 3 coefficients.
Eigen::MatrixXd densePiecewiseInterpolant(const Eigen::VectorXd& times, const Eigen::MatrixXd& points) {
  const Eigen::Index n = times.size() - 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4 * n, 4 * n);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(4 * n, points.rows());
  Eigen::Index row = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = times(i + 1) - times(i);
    a(row, 4 * i) = 1;
    rhs.row(row++) = points.col(i).transpose();
    for (int k = 0; k < 4; ++k) {
      a(row, 4 * i + k) = std::pow(h, k);
    }
    rhs.row(row++) = points.col(i + 1).transpose();
    if (i + 1 < n) {
      for (int k = 1; k < 4; ++k) {
        a(row, 4 * i + k) = k * std::pow(h, k - 1);
      }
      a(row++, 4 * (i + 1) + 1) = -1;
      for (int k = 2; k < 4; ++k) {
        a(row, 4 * i + k) = k * (k - 1) * std::pow(h, k - 2);
      }
      a(row++, 4 * (i + 1) + 2) = -2;
    }
  }
  a(row++, 1) = 1;
  const double h_last = times(n) - times(n - 1);
  for (int k = 1; k < 4; ++k) {
    a(row, 4 * (n - 1) + k) = k * std::pow(h_last, k - 1);
  }
  ++row;
  REQUIRE(row == 4 * n);
  return a.fullPivLu().solve(rhs);
}

// Value of derivative `order` of the dense interpolant at t.
Eigen::Vector3d denseEvaluate(const Eigen::VectorXd& times, const Eigen::MatrixXd& coefficients, double t,
                              int order) {
  const Eigen::Index n = times.size() - 1;
  Eigen::Index i = 0;
  while (i + 1 < n && t >= times(i + 1)) {
    ++i;
  }
  const double tau = t - times(i);
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  for (int k = order; k < 4; ++k) {
    double factor = 1;
    for (int j = 0; j < order; ++j) {
      factor *= k - j;
    }
    value += factor * std::pow(tau, k - order) * coefficients.row(4 * i + k).transpose();
  }
  return value;
}

}  // namespace

TEMPLATE_TEST_CASE("clamped spline interpolates with zero end velocity and is C2", "[bspline]", float, double) {
  using Scalar = TestType;
  using Spline = ClampedCubicBSpline<Scalar, 3, 6>;
  Eigen::Matrix<Scalar, 6, 1> times;
  Eigen::Matrix<Scalar, 3, 6> points;
  kickLikeData(times, points);
  Spline spline;
  REQUIRE(spline.interpolate(times, points) == Status::Ok);
  const Scalar tol = epsilons<Scalar>(64);

  SECTION("passes through every point at its time") {
    for (int i = 0; i < 6; ++i) {
      CHECK_THAT(spline.position(times(i)), IsApprox(points.col(i), tol));
    }
  }
  SECTION("zero velocity at both ends, and clamped outside [t0, tn]") {
    CHECK_THAT(spline.velocity(times(0)), IsApprox(Eigen::Matrix<Scalar, 3, 1>::Zero(), tol * Scalar(10)));
    CHECK_THAT(spline.velocity(times(5)), IsApprox(Eigen::Matrix<Scalar, 3, 1>::Zero(), tol * Scalar(10)));
    CHECK_THAT(spline.position(Scalar(-1)), IsApprox(points.col(0), tol));
    CHECK_THAT(spline.position(Scalar(5)), IsApprox(points.col(5), tol));
    CHECK(spline.velocity(Scalar(-1)) == spline.velocity(times(0)));
    CHECK(spline.acceleration(Scalar(7)) == spline.acceleration(times(5)));
    CHECK(spline.position(std::numeric_limits<Scalar>::quiet_NaN()) == spline.position(times(0)));
  }
  SECTION("de Boor points: first two equal r0, last two equal r5") {
    const auto& d = spline.controlPoints();
    REQUIRE(d.cols() == 8);
    CHECK(d.col(0) == points.col(0));
    CHECK(d.col(1) == points.col(0));
    CHECK(d.col(6) == points.col(5));
    CHECK(d.col(7) == points.col(5));
  }
  SECTION("position, velocity and acceleration continuous at the interior knots") {
    for (Eigen::Index span = 1; span < 5; ++span) {
      const auto left = spline.spanPolynomial(span - 1);
      const auto right = spline.spanPolynomial(span);
      const Scalar h_left = times(span) - times(span - 1);
      const Scalar h_right = times(span + 1) - times(span);
      // One-sided limits from the two spans' polynomials (in s), converted to time derivatives.
      const Eigen::Matrix<Scalar, 3, 1> p_left = left.rowwise().sum();
      const Eigen::Matrix<Scalar, 3, 1> v_left = (left.col(1) + Scalar(2) * left.col(2) + Scalar(3) * left.col(3)) / h_left;
      const Eigen::Matrix<Scalar, 3, 1> a_left = (Scalar(2) * left.col(2) + Scalar(6) * left.col(3)) / (h_left * h_left);
      CHECK_THAT(p_left, IsApprox(right.col(0), tol));
      CHECK_THAT(v_left, IsApprox((right.col(1) / h_right).eval(), tol * Scalar(10)));
      CHECK_THAT(a_left, IsApprox((Scalar(2) * right.col(2) / (h_right * h_right)).eval(), tol * Scalar(100)));
    }
  }
  SECTION("derivatives match central differences") {
    const Scalar h = std::is_same<Scalar, float>::value ? Scalar(1e-3) : Scalar(1e-6);
    const Scalar fd_tol = std::is_same<Scalar, float>::value ? Scalar(2e-2) : Scalar(1e-6);
    for (Scalar t : {Scalar(0.05), Scalar(0.3), Scalar(0.45), Scalar(0.55), Scalar(0.8)}) {
      const auto dp = kickdyn::test::centralDifference([&](Scalar x) { return spline.position(x); }, t, h);
      const auto dv = kickdyn::test::centralDifference([&](Scalar x) { return spline.velocity(x); }, t, h);
      const auto da = kickdyn::test::centralDifference([&](Scalar x) { return spline.acceleration(x); }, t, h);
      CHECK_THAT(spline.velocity(t), IsApprox(dp, fd_tol, fd_tol));
      CHECK_THAT(spline.acceleration(t), IsApprox(dv, fd_tol * Scalar(10), fd_tol));
      CHECK_THAT(spline.jerk(t), IsApprox(da, fd_tol * Scalar(100), fd_tol));
    }
  }
}

TEST_CASE("clamped spline equals the dense C2 interpolant and Eigen's Spline", "[bspline]") {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int count = 2 + trial % 9;
    Eigen::VectorXd times(count);
    Eigen::MatrixXd points(3, count);
    double t = 0;
    for (int i = 0; i < count; ++i) {
      times(i) = t;
      t += 0.02 + unit(random);
      points.col(i) = Eigen::Vector3d(unit(random), unit(random), unit(random)) - Eigen::Vector3d::Constant(0.5);
    }
    ClampedCubicBSpline<double, 3> spline(count);
    REQUIRE(spline.interpolate(times, points) == Status::Ok);
    const Eigen::MatrixXd dense = densePiecewiseInterpolant(times, points);

    using EigenSpline = Eigen::Spline<double, 3, 3>;
    const EigenSpline eigen_spline(spline.knotVector().transpose(), spline.controlPoints());
    for (int k = 0; k <= 200; ++k) {
      const double u = times(count - 1) * k / 200.0;
      Eigen::Vector3d p;
      Eigen::Vector3d v;
      Eigen::Vector3d a;
      spline.evaluate(u, p, v, a);
      const double scale = 1e-12 * (1 + dense.cwiseAbs().maxCoeff());
      CHECK_THAT(p, IsApprox(denseEvaluate(times, dense, u, 0), scale * 10));
      CHECK_THAT(v, IsApprox(denseEvaluate(times, dense, u, 1), scale * 100));
      CHECK_THAT(a, IsApprox(denseEvaluate(times, dense, u, 2), scale * 1e4));
      CHECK_THAT(spline.jerk(u), IsApprox(denseEvaluate(times, dense, u, 3), scale * 1e6));
      const Eigen::Matrix<double, 3, 3> derivatives = eigen_spline.derivatives(u, 2);
      CHECK_THAT(p, IsApprox(derivatives.col(0).eval(), 1e-13));
      CHECK_THAT(v, IsApprox(derivatives.col(1).eval(), 1e-11));
      CHECK_THAT(a, IsApprox(derivatives.col(2).eval(), 1e-9, 1e-11));
    }
  }
}

TEST_CASE("fixed-size and dynamic splines agree; float follows double", "[bspline]") {
  Eigen::Matrix<double, 6, 1> times;
  Eigen::Matrix<double, 3, 6> points;
  kickLikeData(times, points);
  ClampedCubicBSpline<double, 3, 6> fixed;
  ClampedCubicBSpline<double, 3> dynamic(6);
  ClampedCubicBSpline<float, 3, 6> single;
  REQUIRE(fixed.interpolate(times, points) == Status::Ok);
  REQUIRE(dynamic.interpolate(Eigen::VectorXd(times), Eigen::MatrixXd(points)) == Status::Ok);
  REQUIRE(single.interpolate(times.cast<float>(), points.cast<float>()) == Status::Ok);
  CHECK_THAT(Eigen::MatrixXd(dynamic.controlPoints()), IsApprox(Eigen::MatrixXd(fixed.controlPoints()), 1e-15));
  for (double t = 0; t <= 0.9; t += 0.01) {
    CHECK_THAT(dynamic.position(t), IsApprox(fixed.position(t), 1e-15));
    CHECK_THAT(single.position(static_cast<float>(t)).cast<double>().eval(), IsApprox(fixed.position(t), 2e-6));
    CHECK_THAT(single.acceleration(static_cast<float>(t)).cast<double>().eval(),
               IsApprox(fixed.acceleration(t), 2e-3, 1e-5));
  }
}

TEMPLATE_TEST_CASE("clamped spline refuses bad input and keeps its curve", "[bspline]", float, double) {
  using Scalar = TestType;
  Eigen::Matrix<Scalar, 6, 1> times;
  Eigen::Matrix<Scalar, 3, 6> points;
  kickLikeData(times, points);
  ClampedCubicBSpline<Scalar, 3, 6> spline;
  REQUIRE(spline.interpolate(times, points) == Status::Ok);
  const auto before = spline.controlPoints();

  auto repeated = times;
  repeated(3) = repeated(2);
  CHECK(spline.interpolate(repeated, points) == Status::KnotsNotIncreasing);
  auto decreasing = times;
  decreasing(4) = Scalar(0.3);
  CHECK(spline.interpolate(decreasing, points) == Status::KnotsNotIncreasing);
  auto nan_points = points;
  nan_points(1, 2) = std::numeric_limits<Scalar>::quiet_NaN();
  CHECK(spline.interpolate(times, nan_points) == Status::InvalidInput);
  auto inf_times = times;
  inf_times(5) = std::numeric_limits<Scalar>::infinity();
  CHECK(spline.interpolate(inf_times, points) == Status::InvalidInput);
  CHECK(spline.controlPoints() == before);

  ClampedCubicBSpline<Scalar, 3> dynamic(6);
  CHECK(dynamic.interpolate(times.head(1), points.leftCols(1)) == Status::DimensionMismatch);
  CHECK(dynamic.interpolate(times.head(4), points) == Status::DimensionMismatch);
}

TEST_CASE("two points give the cubic with zero end velocities", "[bspline]") {
  ClampedCubicBSpline<double, 1> spline(2);
  REQUIRE(spline.interpolate(Eigen::Vector2d(1, 3), Eigen::RowVector2d(0, 1)) == Status::Ok);
  for (double t = 1; t <= 3; t += 0.125) {
    const double s = (t - 1) / 2;
    CHECK(spline.position(t)(0) == Approx(3 * s * s - 2 * s * s * s).margin(1e-15));
  }
}
