// The kick-foot trajectory against independent truth: the construction's geometric relations, dense sampling
// of the reach (with golden-section refinement, no use of the library's exact maximum), the speed search's
// optimality, left/right mirror symmetry, float against double, and every refused input.
#include "kickdyn/kick/foot_clearance.hpp"
#include "kickdyn/kick/kick_foot_trajectory.hpp"
#include "kickdyn/robots/nao_feet.hpp"
#include "kickdyn/robots/nao_kick_geometry.hpp"

#include <catch2/catch.hpp>

#include "support/approx.hpp"
#include "support/outline_sampling.hpp"
#include "support/test_subset.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using kickdyn::KickFoot;
using kickdyn::KickFootTrajectory;
using kickdyn::KickGeometry;
using kickdyn::KickRequest;
using kickdyn::Status;
using kickdyn::test::IsApprox;

namespace {

// max over t of ‖B(t) − c‖² by 20000 samples, then golden-section search around the best one.
template <typename Spline, typename Centre>
double sampledMaxSquaredDistance(const Spline& spline, const Centre& centre) {
  auto f = [&](double t) {
    return (spline.position(static_cast<typename Spline::Point::Scalar>(t)).template cast<double>() -
            centre.template cast<double>())
        .squaredNorm();
  };
  const double t0 = static_cast<double>(spline.startTime());
  const double t1 = static_cast<double>(spline.endTime());
  const int n = 20000;
  int best = 0;
  double best_value = f(t0);
  for (int k = 1; k <= n; ++k) {
    const double value = f(t0 + (t1 - t0) * k / n);
    if (value > best_value) {
      best_value = value;
      best = k;
    }
  }
  double a = t0 + (t1 - t0) * std::max(best - 1, 0) / n;
  double b = t0 + (t1 - t0) * std::min(best + 1, n) / n;
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 200; ++it) {
    const double x1 = b - ratio * (b - a);
    const double x2 = a + ratio * (b - a);
    (f(x1) < f(x2) ? a : b) = f(x1) < f(x2) ? x1 : x2;
  }
  return std::max(best_value, f(0.5 * (a + b)));
}

// The curve for speed v built from the (separately tested) parts, independent of the speed search.
template <typename Scalar>
kickdyn::ClampedCubicBSpline<Scalar, 3, 6> curveAt(const KickFootTrajectory<Scalar>& trajectory,
                                                   const KickGeometry<Scalar>& geometry, Scalar v) {
  Eigen::Matrix<Scalar, 6, 1> knots;
  REQUIRE(kickdyn::centripetalKickTiming(trajectory.referencePoints(), trajectory.duration(), v, geometry.timing(),
                                         knots) == Status::Ok);
  kickdyn::ClampedCubicBSpline<Scalar, 3, 6> spline;
  REQUIRE(spline.interpolate(knots, trajectory.referencePoints()) == Status::Ok);
  return spline;
}

template <typename Scalar>
KickRequest<Scalar> request(double x, double y, double degrees, double duration, double speed,
                            KickFoot foot = KickFoot::Right) {
  KickRequest<Scalar> r;
  r.ball = Eigen::Vector2d(x, y).cast<Scalar>();
  r.direction = KickRequest<Scalar>::directionFromDegrees(static_cast<Scalar>(degrees));
  r.duration = static_cast<Scalar>(duration);
  r.speed = static_cast<Scalar>(speed);
  r.kick_foot = foot;
  return r;
}

}  // namespace

TEMPLATE_TEST_CASE("kick construction: contact, reference points, knots", "[kick]", float, double) {
  using Scalar = TestType;
  const auto geometry = kickdyn::nao::kickGeometry<Scalar>();
  const double tol = std::is_same<Scalar, float>::value ? 1e-5 : 1e-13;
  // (0.145, −0.12) at −20°: with the sole outline's front contour (4.5 mm behind B-Human's 2013 one there) the ball
  // at x = 0.15 leaves no room to swing out within reach (BallOutOfReach); 5 mm closer is the same foot path.
  for (const auto& [x, y, degrees] : {std::tuple{0.145, -0.12, -20.0}, std::tuple{0.15, -0.1, -10.0},
                                      std::tuple{0.15, -0.1, 0.0}, std::tuple{0.15, -0.1, 20.0},
                                      std::tuple{0.15, -0.08, 45.0}}) {
    KickFootTrajectory<Scalar> trajectory;
    REQUIRE(trajectory.build(geometry, request<Scalar>(x, y, degrees, 0.9, 1.0)) == Status::Ok);
    const Eigen::Vector2d d = trajectory.direction().template cast<double>();
    const Eigen::Matrix<double, 3, 6> r = trajectory.referencePoints().template cast<double>();
    const Eigen::Vector2d b = trajectory.ballReference().template cast<double>();
    // b + C_foot(t_bc) = p_ball, and the contour's tangent there is orthogonal to d (eq. (3)).
    CHECK_THAT((b + trajectory.contactPoint().template cast<double>()).eval(),
               IsApprox(Eigen::Vector2d(x, y), tol));
    const Eigen::Vector2d tangent =
        trajectory.footContour().velocity(trajectory.contactParameter()).template cast<double>();
    CHECK(std::abs(tangent.normalized().dot(d)) < (std::is_same<Scalar, float>::value ? 1e-4 : 1e-12));
    CHECK_THAT(r.col(0), IsApprox(geometry.start.template cast<double>().eval(), tol));
    CHECK_THAT(r.col(5), IsApprox(geometry.end.template cast<double>().eval(), tol));
    const double lambda1 = static_cast<double>(geometry.lambda1);
    const double lambda2 = static_cast<double>(geometry.lambda2);
    CHECK_THAT(r.col(2).head<2>().eval(), IsApprox((b - lambda1 * d).eval(), tol));
    CHECK_THAT(r.col(3).head<2>().eval(), IsApprox((b + lambda2 * d).eval(), tol));
    const Eigen::Vector2d hip = geometry.support_hip.template head<2>().template cast<double>();
    const Eigen::Vector3d kick_hip = geometry.kick_hip.template cast<double>();
    // s1 on the strike circle or on the inner reach boundary, whichever is nearer to b; s2 likewise, or pulled
    // back to the support-leg margin; never outside either.
    const double lateral_limit = hip.y() - static_cast<double>(geometry.support_leg_margin);
    for (int i : {1, 4}) {
      const double circle = (r.col(i).head<2>() - hip).norm();
      const double reach = (r.col(i) - kick_hip).norm();
      CHECK(circle <= 0.16 + tol);
      CHECK(reach <= 0.23 + tol);
      const bool on_boundary = std::abs(circle - 0.16) < tol || std::abs(reach - 0.23) < tol ||
                               std::abs(r(1, i) - lateral_limit) < tol;
      CHECK(on_boundary);
    }
    CHECK(r(1, 1) <= lateral_limit + tol);
    CHECK(r(1, 4) <= lateral_limit + tol);
    for (int i = 1; i < 5; ++i) {
      CHECK(r(2, i) == Approx(0.02).margin(tol));
      const Eigen::Vector2d along = r.col(i).head<2>() - b;
      CHECK(std::abs(along.x() * d.y() - along.y() * d.x()) < tol);  // on the kick line
    }
    const auto knots = trajectory.knots();
    CHECK(knots(0) == Scalar(0));
    CHECK(knots(5) == Scalar(0.9));
    CHECK(static_cast<double>(knots(3) - knots(2)) ==
          Approx((lambda1 + lambda2) / static_cast<double>(trajectory.speed())).margin(tol * 10));
    for (int i = 0; i < 6; ++i) {
      CHECK_THAT(trajectory.spline().position(knots(i)).template cast<double>().eval(),
                 IsApprox(r.col(i).eval(), tol * 10));
    }
  }
}

TEMPLATE_TEST_CASE("speed search: reachable after reduction, and v' is the largest", "[kick]", float, double) {
  using Scalar = TestType;
  const auto geometry = kickdyn::nao::kickGeometry<Scalar>();
  const bool single = std::is_same<Scalar, float>::value;
  const double epsilon = single ? 1e-3 : 1e-7;
  int reduced = 0;
  for (const auto& [x, y, degrees, speed] : {std::tuple{0.15, -0.1, -10.0, 2.5}, std::tuple{0.15, -0.1, 0.0, 3.0},
                                             std::tuple{0.15, -0.08, 45.0, 3.0}, std::tuple{0.15, -0.1, 0.0, 1.0}}) {
    KickFootTrajectory<Scalar> trajectory;
    REQUIRE(trajectory.build(geometry, request<Scalar>(x, y, degrees, 0.9, speed)) == Status::Ok);
    const double reach2 = std::pow(static_cast<double>(geometry.max_reach), 2);
    const double v = static_cast<double>(trajectory.speed());
    CHECK(static_cast<double>(trajectory.contactSpeed()) <= speed * (1 + 1e-4));
    // Dense check of the delivered curve.
    const double max_now = sampledMaxSquaredDistance(trajectory.spline(), trajectory.kickHip());
    CHECK(max_now <= reach2 * (1 + (single ? 1e-5 : 1e-12)));
    CHECK(static_cast<double>(trajectory.farthestPoint().squared_distance) ==
          Approx(max_now).epsilon(single ? 1e-5 : 1e-12));
    // The delivered curve is the one the parts give at v'.
    const auto rebuilt = curveAt(trajectory, geometry, trajectory.speed());
    CHECK(rebuilt.controlPoints() == trajectory.spline().controlPoints());
    if (trajectory.speedReduced()) {
      ++reduced;
      CHECK(static_cast<double>(trajectory.contactSpeed()) < speed);
      CHECK(sampledMaxSquaredDistance(trajectory.requestedSpeedSpline(), trajectory.kickHip()) > reach2);
      // A little faster is already out of reach.
      const auto faster = curveAt(trajectory, geometry, static_cast<Scalar>(v * (1 + epsilon)));
      CHECK(sampledMaxSquaredDistance(faster, trajectory.kickHip()) > reach2);
    } else {
      CHECK(static_cast<double>(trajectory.contactSpeed()) == Approx(speed).epsilon(1e-4));
    }
  }
  CHECK(reduced == 3);
}

TEST_CASE("exact farthest point equals dense sampling on random splines", "[kick]") {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  // The sanitizer run takes the first 250 splines (support/test_subset.hpp): all 1000 cost it about 30 s.
  const int trials = kickdyn::test::subsetRun() ? 250 : 1000;
  for (int trial = 0; trial < trials; ++trial) {
    Eigen::Matrix<double, 6, 1> times;
    Eigen::Matrix<double, 3, 6> points;
    double t = 0;
    for (int i = 0; i < 6; ++i) {
      times(i) = t;
      t += 0.05 + 0.5 * (1 + unit(random));
      points.col(i) = Eigen::Vector3d(unit(random), unit(random), unit(random));
    }
    kickdyn::ClampedCubicBSpline<double, 3, 6> spline;
    REQUIRE(spline.interpolate(times, points) == Status::Ok);
    const Eigen::Vector3d centre(0.3 * unit(random), 0.3 * unit(random), 0.3 * unit(random));
    const auto farthest = kickdyn::farthestPoint(spline, centre);
    CHECK(farthest.squared_distance == Approx(sampledMaxSquaredDistance(spline, centre)).epsilon(1e-12));
    CHECK(farthest.squared_distance == Approx((spline.position(farthest.time) - centre).squaredNorm()).epsilon(1e-12));
  }
}

TEMPLATE_TEST_CASE("left kick is the mirror image of the right kick", "[kick]", float, double) {
  using Scalar = TestType;
  const auto geometry = kickdyn::nao::kickGeometry<Scalar>();
  for (const auto& [x, y, degrees, speed] : {std::tuple{0.15, -0.1, 0.0, 3.0}, std::tuple{0.15, -0.08, 30.0, 1.0},
                                             std::tuple{0.145, -0.12, -20.0, 2.0}}) {
    KickFootTrajectory<Scalar> right;
    KickFootTrajectory<Scalar> left;
    REQUIRE(right.build(geometry, request<Scalar>(x, y, degrees, 0.9, speed, KickFoot::Right)) == Status::Ok);
    REQUIRE(left.build(geometry, request<Scalar>(x, -y, -degrees, 0.9, speed, KickFoot::Left)) == Status::Ok);
    const Eigen::Matrix<Scalar, 3, 1> flip(Scalar(1), Scalar(-1), Scalar(1));
    const Scalar tol = kickdyn::test::epsilons<Scalar>(256);
    CHECK(left.speed() == Approx(right.speed()).epsilon(tol * 100));
    CHECK(left.contactParameter() == Approx(right.contactParameter()).margin(tol * 10));
    CHECK_THAT(left.referencePoints(), IsApprox((flip.asDiagonal() * right.referencePoints()).eval(), tol));
    CHECK_THAT(left.kickHip(), IsApprox(right.kickHip().cwiseProduct(flip).eval(), tol));
    for (int k = 0; k <= 50; ++k) {
      const Scalar t = right.duration() * static_cast<Scalar>(k) / Scalar(50);
      CHECK_THAT(left.spline().position(t), IsApprox(right.spline().position(t).cwiseProduct(flip).eval(), tol * 10));
    }
  }
}

TEST_CASE("float build follows the double build", "[kick]") {
  const auto geometry = kickdyn::nao::kickGeometry<double>();
  for (const auto& [y, degrees, speed] : {std::tuple{-0.1, 0.0, 1.0}, std::tuple{-0.1, 0.0, 3.0},
                                          std::tuple{-0.08, 30.0, 1.3}, std::tuple{-0.115, -20.0, 2.0}}) {
    KickFootTrajectory<double> reference;
    KickFootTrajectory<float> single;
    REQUIRE(reference.build(geometry, request<double>(0.15, y, degrees, 0.9, speed)) == Status::Ok);
    REQUIRE(single.build(geometry.cast<float>(), request<float>(0.15, y, degrees, 0.9, speed)) == Status::Ok);
    CHECK(static_cast<double>(single.speed()) == Approx(reference.speed()).epsilon(1e-4));
    for (double t = 0; t <= 0.9; t += 0.01) {
      CHECK_THAT(single.spline().position(static_cast<float>(t)).cast<double>().eval(),
                 IsApprox(reference.spline().position(t), 1e-5));
    }
  }
}

TEMPLATE_TEST_CASE("every bad request gets its named status, never a NaN curve", "[kick]", float, double) {
  using Scalar = TestType;
  const auto geometry = kickdyn::nao::kickGeometry<Scalar>();
  KickFootTrajectory<Scalar> trajectory;
  REQUIRE(trajectory.build(geometry, request<Scalar>(0.15, -0.1, 0, 0.9, 1.0)) == Status::Ok);
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const auto kept_points = trajectory.referencePoints();
  const auto kept_control = trajectory.spline().controlPoints();
  auto expect = [&](const KickRequest<Scalar>& r, Status status) {
    CHECK(trajectory.build(geometry, r) == status);
    CHECK(trajectory.referencePoints() == kept_points);
    CHECK(trajectory.spline().controlPoints() == kept_control);
    CHECK(trajectory.status() == status);
    CHECK(std::string(trajectory.message()).size() > 3);
    for (int k = 0; k <= 20; ++k) {
      CHECK(trajectory.spline().position(Scalar(0.045) * static_cast<Scalar>(k)).allFinite());
    }
  };
  auto r = request<Scalar>(0.15, -0.1, 0, 0.9, 1.0);
  r.ball.x() = nan;
  expect(r, Status::InvalidInput);
  r = request<Scalar>(0.15, -0.1, 0, 0.9, 1.0);
  r.direction.y() = inf;
  expect(r, Status::InvalidInput);
  r = request<Scalar>(0.15, -0.1, 0, 0.9, 1.0);
  r.speed = inf;
  expect(r, Status::InvalidInput);
  r = request<Scalar>(0.15, -0.1, 0, 0.9, 1.0);
  r.direction.setZero();
  expect(r, Status::ZeroDirection);
  expect(request<Scalar>(0.15, -0.1, 0, 0.0, 1.0), Status::NonPositiveDuration);
  expect(request<Scalar>(0.15, -0.1, 0, -1.0, 1.0), Status::NonPositiveDuration);
  expect(request<Scalar>(0.15, -0.1, 0, 0.9, 0.0), Status::NonPositiveSpeed);
  expect(request<Scalar>(0.15, -0.1, 0, 0.9, -2.0), Status::NonPositiveSpeed);
  expect(request<Scalar>(0.15, -0.1, 0, 0.15, 1.0), Status::DurationTooShort);
  expect(request<Scalar>(0.8, -0.1, 0, 0.9, 1.0), Status::BallOutOfReach);   // far beyond the strike circle
  expect(request<Scalar>(0.15, -0.3, 0, 0.9, 1.0), Status::BallOutOfReach);  // kick line misses the circle
  expect(request<Scalar>(0.15, -0.1, 180, 0.9, 1.0), Status::NoContactPoint);  // backwards
  expect(request<Scalar>(0.15, -0.04, 0, 0.9, 1.0), Status::DirectionIntoSupportLeg);
  expect(request<Scalar>(0.15, -0.1, -40, 0.9, 1.0), Status::DirectionIntoSupportLeg);  // comes from inside

  auto broken = geometry;
  broken.max_reach = nan;
  CHECK(trajectory.build(broken, request<Scalar>(0.15, -0.1, 0, 0.9, 1.0)) == Status::InvalidInput);

  // A reach that only just holds the reference points: every curve bulges out near them.
  KickFootTrajectory<Scalar> ok;
  REQUIRE(ok.build(geometry, request<Scalar>(0.15, -0.1, 0, 0.9, 1.0)) == Status::Ok);
  Scalar farthest_reference(0);
  for (int i = 0; i < 6; ++i) {
    farthest_reference = std::max(farthest_reference, (ok.referencePoints().col(i) - geometry.kick_hip).norm());
  }
  auto tight = geometry;
  tight.reach_margin = Scalar(0);
  tight.max_reach = farthest_reference * (Scalar(1) + kickdyn::test::epsilons<Scalar>(4));
  CHECK(trajectory.build(tight, request<Scalar>(0.15, -0.1, 0, 0.9, 1.0)) == Status::NoFeasibleSpeed);
}

TEMPLATE_TEST_CASE("sole outline distance equals a brute-force sampling of both outlines", "[kick]", float, double) {
  using Vector2 = Eigen::Matrix<TestType, 2, 1>;
  const auto kick = kickdyn::nao::soleOutline<TestType>(kickdyn::nao::Side::Right);
  const auto support = kickdyn::nao::soleOutline<TestType>(kickdyn::nao::Side::Left);
  const auto kick_d = kickdyn::nao::soleOutline<double>(kickdyn::nao::Side::Right);
  const auto support_d = kickdyn::nao::soleOutline<double>(kickdyn::nao::Side::Left);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> x(-0.17, 0.17), y(-0.12, -0.04);  // around the side-by-side contact
  int apart = 0, overlapping = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Vector2d offset(x(random), y(random));
    CAPTURE(offset.transpose());
    bool overlap = false;
    // Brute force, independent of foot_clearance.hpp: both outlines sampled every 0.5 mm, winding number inside.
    const double sampled = kickdyn::test::sampledOutlineDistance(kick_d, offset, support_d, 0.0005, overlap);
    const double computed =
        static_cast<double>(kickdyn::signedPolygonDistance(kick, Vector2(offset.cast<TestType>()), support));
    if (overlap) {
      ++overlapping;
      CHECK(computed <= 0.0);
    } else {
      ++apart;
      // Each true boundary point has a sample within 0.25 mm: sampled − 0.5 mm ≤ true distance ≤ sampled.
      CHECK(computed <= sampled + 1e-6);
      CHECK(computed >= sampled - 0.0005 - 1e-6);
    }
  }
  CHECK(apart > 10);
  CHECK(overlapping > 10);
  // Side by side at the documented widths: inner edges 38.8 mm from each origin, so 5 mm apart at y = −82.5 mm.
  CHECK(static_cast<double>(kickdyn::signedPolygonDistance(kick, Vector2(TestType(0), TestType(-0.0825)), support)) ==
        Approx(0.0825 - 0.03877 - 0.03877).margin(1e-6));
  // Overlapping by 3.04 mm in y: minus the depth of the deepest vertex, whose neighbouring edges slope by 0.09-0.11
  // (cos ≈ 0.994), i.e. about 3.02 mm.
  CHECK(static_cast<double>(kickdyn::signedPolygonDistance(kick, Vector2(TestType(0), TestType(-0.0745)), support)) ==
        Approx(-(0.03877 + 0.03877 - 0.0745)).margin(4e-5));
}

TEMPLATE_TEST_CASE("disc-to-outline distance equals a brute-force sampling of the outline", "[kick]", float, double) {
  // Independent: the outline sampled every 0.2 mm along its edges (winding number for inside); the disc overlaps the
  // sole exactly when its centre is inside or closer to the samples than its radius.
  using Vector2 = Eigen::Matrix<TestType, 2, 1>;
  const auto outline = kickdyn::nao::soleOutline<TestType>(kickdyn::nao::Side::Right);
  const auto outline_d = kickdyn::nao::soleOutline<double>(kickdyn::nao::Side::Right);
  const Eigen::Vector2d origin(0.0, -0.1);  // the resting right kick foot of nao::kickGeometry()
  const std::vector<Eigen::Vector2d> samples = kickdyn::test::sampleOutline(outline_d, origin, 0.0002);
  auto inside = [&](const Eigen::Vector2d& c) { return kickdyn::test::insideOutline(c, outline_d, origin); };
  std::mt19937 random(9);
  std::uniform_real_distribution<double> x(-0.12, 0.2), y(-0.2, 0.0);
  const double radius = 0.05;
  int overlapping = 0, apart = 0, centre_inside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector2d centre(x(random), y(random));
    CAPTURE(centre.transpose());
    const double nearest = kickdyn::test::nearestSampleDistance(centre, samples);
    const bool in = inside(centre);
    const double computed = static_cast<double>(kickdyn::signedDiscPolygonDistance(
        Vector2(centre.cast<TestType>()), TestType(radius), outline, Vector2(origin.cast<TestType>())));
    // The sampled distance is at most 0.1 mm above the true one (samples 0.2 mm apart on straight edges).
    const double expected = in ? -nearest - radius : nearest - radius;
    CHECK(computed == Approx(expected).margin(0.0001 + 1e-5));
    if (in) ++centre_inside;
    if (computed < 0) {
      ++overlapping;
      CHECK((in || nearest < radius + 0.0001 + 1e-5));
    } else {
      ++apart;
      CHECK_FALSE(in);
      CHECK(nearest >= radius - 1e-5);
    }
  }
  CHECK(overlapping > 30);
  CHECK(apart > 30);
  CHECK(centre_inside > 3);
  // The resting sole's front (x = 0.09942 m at y = −0.0898 m): a 100 mm ball centred 0.1494 m ahead touches it.
  CHECK(static_cast<double>(kickdyn::signedDiscPolygonDistance(Vector2(TestType(0.15), TestType(-0.08985)),
                                                               TestType(radius), outline,
                                                               Vector2(origin.cast<TestType>()))) ==
        Approx(0.15 - 0.09942 - radius).margin(1e-6));
}

TEMPLATE_TEST_CASE("the curve passes the ball at the requested speed (central difference)", "[kick]", float, double) {
  using Scalar = TestType;
  const auto geometry = kickdyn::nao::kickGeometry<Scalar>();
  const bool single = std::is_same<Scalar, float>::value;
  for (const auto& [x, y, degrees, speed] :
       {std::tuple{0.15, -0.09, 0.0, 1.0}, std::tuple{0.15, -0.1, 25.0, 1.0}, std::tuple{0.15, -0.1, -10.0, 1.3},
        std::tuple{0.15, -0.08, 30.0, 1.0}, std::tuple{0.15, -0.1, 0.0, 3.0}}) {
    CAPTURE(x, y, degrees, speed);
    KickFootTrajectory<Scalar> trajectory;
    REQUIRE(trajectory.build(geometry, request<Scalar>(x, y, degrees, 0.9, speed)) == Status::Ok);
    // Where the origin crosses the ball reference point's normal line: the first sign change of (B − b)·d in 1 ms
    // steps, then bisection, from positions only.
    const Eigen::Vector2d b = trajectory.ballReference().template cast<double>();
    const Eigen::Vector2d d = trajectory.direction().template cast<double>();
    auto position = [&](double t) {
      return trajectory.spline().position(static_cast<Scalar>(t)).template cast<double>().eval();
    };
    auto side = [&](double t) { return (position(t).template head<2>() - b).dot(d); };
    double low = 0, high = 0;
    for (double t = 0.001; t <= 0.9; t += 0.001) {
      if (side(t) >= 0) {
        low = t - 0.001;
        high = t;
        break;
      }
    }
    REQUIRE(high > 0);
    for (int i = 0; i < 40; ++i) (side(0.5 * (low + high)) < 0 ? low : high) = 0.5 * (low + high);
    const double t_c = 0.5 * (low + high);
    const double h = single ? 1e-3 : 1e-5;
    const double speed_at_contact = ((position(t_c + h) - position(t_c - h)) / (2 * h)).norm();
    CHECK(static_cast<double>(trajectory.contactTime()) == Approx(t_c).margin(single ? 1e-4 : 1e-8));
    CHECK(static_cast<double>(trajectory.contactSpeed()) == Approx(speed_at_contact).epsilon(single ? 2e-3 : 1e-6));
    if (!trajectory.speedReduced()) {
      CHECK(speed_at_contact == Approx(speed).epsilon(single ? 3e-3 : 1e-4));
    } else {
      CHECK(speed_at_contact < speed);
    }
  }
}

TEMPLATE_TEST_CASE("stretched segments: longer curve through the same points, the ball passed at the same speed",
                   "[kick]", float, double) {
  using Scalar = TestType;
  const auto geometry = kickdyn::nao::kickGeometry<Scalar>();
  const bool single = std::is_same<Scalar, float>::value;
  KickFootTrajectory<Scalar> plain;
  REQUIRE(plain.build(geometry, request<Scalar>(0.15, -0.09, 0.0, 0.9, 1.0)) == Status::Ok);
  CHECK(static_cast<double>(plain.duration()) == Approx(0.9).margin(1e-6));
  CHECK(static_cast<double>(plain.requestedDuration()) == Approx(0.9).margin(1e-6));
  typename KickFootTrajectory<Scalar>::Stretch stretch;
  stretch << Scalar(1.3), Scalar(1.6), Scalar(1), Scalar(1.8), Scalar(1.2);
  KickFootTrajectory<Scalar> slow;
  REQUIRE(slow.build(geometry, request<Scalar>(0.15, -0.09, 0.0, 0.9, 1.0), stretch) == Status::Ok);
  // The knots are those of centripetalKickTiming with the stretch at the built timing speed, ending at their sum.
  auto timing = geometry.timing();
  timing.segment_stretch = stretch;
  Eigen::Matrix<Scalar, 6, 1> knots;
  REQUIRE(kickdyn::centripetalKickTiming(slow.referencePoints(), Scalar(0.9), slow.speed(), timing, knots) ==
          Status::Ok);
  for (int i = 0; i < 6; ++i) {
    CHECK(static_cast<double>(slow.knots()(i)) == Approx(static_cast<double>(knots(i))).margin(single ? 1e-5 : 1e-12));
  }
  CHECK(static_cast<double>(slow.duration()) == Approx(static_cast<double>(knots(5))).margin(single ? 1e-5 : 1e-12));
  CHECK(slow.duration() > plain.duration() + Scalar(0.2));
  CHECK(static_cast<double>(slow.requestedDuration()) == Approx(0.9).margin(1e-6));
  CHECK(slow.segmentStretch() == stretch);
  CHECK((slow.referencePoints() - plain.referencePoints()).norm() <= Scalar(1e-6));
  // Same contact speed, checked by a central difference of the positions at contact.
  CHECK(static_cast<double>(slow.contactSpeed()) == Approx(1.0).epsilon(single ? 3e-3 : 1e-4));
  const double t_c = static_cast<double>(slow.contactTime());
  const double h = single ? 1e-3 : 1e-5;
  const Eigen::Vector3d ahead = slow.spline().position(static_cast<Scalar>(t_c + h)).template cast<double>();
  const Eigen::Vector3d behind = slow.spline().position(static_cast<Scalar>(t_c - h)).template cast<double>();
  CHECK(((ahead - behind) / (2 * h)).norm() == Approx(1.0).epsilon(single ? 3e-3 : 1e-4));
  // The curve ends at rest at the end point, at its own duration.
  Eigen::Matrix<Scalar, 3, 1> p, v, a;
  slow.evaluate(slow.duration(), p, v, a);
  CHECK(static_cast<double>((p - slow.referencePoints().col(5)).norm()) <= 1e-6);
  CHECK(static_cast<double>(v.norm()) <= 1e-6);
  // A bad factor is refused and leaves the built curve.
  stretch(1) = Scalar(-1);
  CHECK(slow.build(geometry, request<Scalar>(0.15, -0.09, 0.0, 0.9, 1.0), stretch) == Status::InvalidInput);
  CHECK(static_cast<double>(slow.duration()) == Approx(static_cast<double>(knots(5))).margin(single ? 1e-5 : 1e-12));
}
