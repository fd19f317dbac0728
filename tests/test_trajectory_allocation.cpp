// The per-cycle kick-foot calls allocate nothing: evaluation, the whole build (speed search included), the
// fixed-size spline interpolation and a dynamic spline re-interpolated at its size.
#include "support/no_allocation.hpp"

#include "kickdyn/kick/kick_foot_trajectory.hpp"
#include "kickdyn/robots/nao_kick_geometry.hpp"

#include <catch2/catch.hpp>

using kickdyn::Status;

TEMPLATE_TEST_CASE("kick-foot trajectory build and evaluation allocate nothing", "[kick][allocation]", float,
                   double) {
  using Scalar = TestType;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const auto geometry = kickdyn::nao::kickGeometry<Scalar>();
  kickdyn::KickRequest<Scalar> request;
  request.ball = Eigen::Matrix<Scalar, 2, 1>(Scalar(0.15), Scalar(-0.1));
  request.direction = kickdyn::KickRequest<Scalar>::directionFromDegrees(Scalar(-10));
  request.speed = Scalar(2.5);  // reduced: exercises the whole speed search
  auto left = request;
  left.kick_foot = kickdyn::KickFoot::Left;
  left.ball.y() = -left.ball.y();
  left.direction.y() = -left.direction.y();
  kickdyn::KickFootTrajectory<Scalar> trajectory;
  Vector3 p;
  Vector3 v;
  Vector3 a;
  Scalar sum(0);
  Status right_status;
  Status left_status;
  Status bad_status;
  bool reduced = false;
  std::size_t violations = 0;
  {
    // No Catch assertions in here: a failing one would allocate its message.
    kickdyn::test::NoAllocationScope scope;
    right_status = trajectory.build(geometry, request);
    reduced = trajectory.speedReduced();
    left_status = trajectory.build(geometry, left);
    auto bad = request;
    bad.speed = Scalar(-1);
    bad_status = trajectory.build(geometry, bad);
    for (int k = 0; k <= 100; ++k) {
      trajectory.evaluate(trajectory.duration() * static_cast<Scalar>(k) / Scalar(100), p, v, a);
      sum += p.sum() + v.sum() + a.sum() + trajectory.spline().jerk(Scalar(0.01) * static_cast<Scalar>(k)).sum();
    }
    violations = scope.violations();
  }
  CHECK(violations == 0);
  CHECK(right_status == Status::Ok);
  CHECK(reduced);
  CHECK(left_status == Status::Ok);
  CHECK(bad_status == Status::NonPositiveSpeed);
  CHECK(std::isfinite(static_cast<double>(sum)));
}

TEST_CASE("spline interpolation allocates nothing at a fixed or unchanged size", "[bspline][allocation]") {
  Eigen::Matrix<double, 6, 1> times;
  times << 0, 0.2, 0.4, 0.5, 0.6, 0.9;
  Eigen::Matrix<double, 3, 6> points = Eigen::Matrix<double, 3, 6>::Random();
  kickdyn::ClampedCubicBSpline<double, 3, 6> fixed;
  kickdyn::ClampedCubicBSpline<double, 3> dynamic(6);
  const Eigen::VectorXd dynamic_times = times;
  const Eigen::MatrixXd dynamic_points = points;
  std::size_t violations = 0;
  Status statuses[2];
  bool finite = false;
  double farthest = 0;
  {
    kickdyn::test::NoAllocationScope scope;
    statuses[0] = fixed.interpolate(times, points);
    statuses[1] = dynamic.interpolate(dynamic_times, dynamic_points);
    finite = dynamic.position(0.3).allFinite();
    farthest = kickdyn::farthestPoint(fixed, Eigen::Vector3d::Zero()).squared_distance;
    violations = scope.violations();
  }
  CHECK(violations == 0);
  CHECK(statuses[0] == Status::Ok);
  CHECK(statuses[1] == Status::Ok);
  CHECK(finite);
  CHECK(farthest > 0);
}
