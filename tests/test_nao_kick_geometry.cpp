// The NAO front contours are least-squares Bezier fits, recomputed here and compared with the numbers in their
// header: the engine's (rightSoleFrontContour) of the front of the sole outline (nao_feet.hpp, B-Human 2025), the
// paper's and the trajectory's (rightFootFrontContour) of the 11 measured points of B-Human's code release 2013
// (Config/footFrontContour.cfg, right foot, mm). Also: the default geometry validates, and mirrors cleanly.
#include "kickdyn/robots/nao_feet.hpp"
#include "kickdyn/robots/nao_kick_geometry.hpp"

#include <catch2/catch.hpp>

#include "support/approx.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace {
// x, y [mm] of the measured contour, in order from the inner (+y) to the outer (−y) side of the right foot.
const std::vector<Eigen::Vector2d> kMeasured2013 = {{64.716, 38.435},  {80.399, 36.842},   {93.315, 31.558},
                                                    {100.863, 19.56},  {104.2176, 1.8693}, {101.618, -16.078},
                                                    {95.831, -28.826}, {86.270, -37.045},  {75.955, -43.083},
                                                    {64.465, -46.773}, {53.394, -48.199}};

struct ContourFit {
  Eigen::Matrix<double, 2, 4> points;  // [m]
  double rms = 0;                      // residual in x [mm]
  double max = 0;
};

// B-Human's method: ends = first and last point, p1.y = p0.y and p2.y = p3.y, so the curve's y is
// y0 + (y3 − y0)(3t² − 2t³); solve it for each point's t (bisection, monotone), then x is linear in the two inner x's.
ContourFit fitContour(const std::vector<Eigen::Vector2d>& measured_mm) {
  const auto n = static_cast<Eigen::Index>(measured_mm.size());
  const double x0 = measured_mm.front().x();
  const double y0 = measured_mm.front().y();
  const double x3 = measured_mm.back().x();
  const double y3 = measured_mm.back().y();
  Eigen::MatrixX2d design(n, 2);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector2d& point = measured_mm[static_cast<std::size_t>(k)];
    const double s = (point.y() - y0) / (y3 - y0);
    double lo = 0;
    double hi = 1;
    for (int it = 0; it < 200; ++it) {
      const double m = 0.5 * (lo + hi);
      (3 * m * m - 2 * m * m * m < s ? lo : hi) = m;
    }
    const double t = 0.5 * (lo + hi);
    const double u = 1 - t;
    design(k, 0) = 3 * t * u * u;
    design(k, 1) = 3 * t * t * u;
    rhs(k) = point.x() - x0 * u * u * u - x3 * t * t * t;
  }
  const Eigen::Vector2d inner = design.colPivHouseholderQr().solve(rhs);
  const Eigen::VectorXd residual = design * inner - rhs;
  ContourFit fit;
  fit.points << x0, inner(0), inner(1), x3, y0, y0, y3, y3;
  fit.points *= 1e-3;
  fit.rms = std::sqrt(residual.squaredNorm() / static_cast<double>(n));
  fit.max = residual.cwiseAbs().maxCoeff();
  return fit;
}

// The largest distance [mm] of the points from the curve (brute-force sampling, 0.05 µm steps along t ∈ [0, 1]).
double largestDistance(const kickdyn::CubicBezier<double, 2>& contour, const std::vector<Eigen::Vector2d>& mm) {
  double largest = 0;
  for (const Eigen::Vector2d& point : mm) {
    double nearest = 1e9;
    for (int i = 0; i <= 20000; ++i) {
      nearest = std::min(nearest, (contour.position(i / 20000.0) * 1e3 - point).norm());
    }
    largest = std::max(largest, nearest);
  }
  return largest;
}
}  // namespace

TEST_CASE("NAO engine's front contour is the front of the sole outline", "[nao][kick]") {
  // The right sole's front from its inner extreme (largest y) round the toe to its outer extreme: the left
  // outline's points 1..10 (counter-clockwise from the inner side), mirrored.
  const auto left = kickdyn::nao::soleOutline<double>(kickdyn::nao::Side::Left);
  std::vector<Eigen::Vector2d> front;
  for (std::size_t i = 1; i <= 10; ++i) {
    front.emplace_back(1e3 * left[i].x(), -1e3 * left[i].y());
  }
  // The ends are where the outline turns from the sides to the front: lateral extremes (the inner side's largest
  // y; the outer side's smallest y of the front half, the heel being wider), so a tangent parallel to x is right.
  CHECK(-left[1].y() > -left[0].y());
  CHECK(-left[1].y() > -left[2].y());
  CHECK(-left[10].y() < -left[9].y());
  CHECK(-left[10].y() < -left[11].y());
  double inner = -1;
  for (const auto& point : kickdyn::nao::soleOutline<double>(kickdyn::nao::Side::Right)) {
    inner = std::max(inner, point.y());
  }
  CHECK(front.front().y() == Approx(1e3 * inner));

  const ContourFit fit = fitContour(front);
  CHECK(fit.rms == Approx(1.104).margin(5e-4));
  CHECK(fit.max == Approx(2.050).margin(5e-4));
  const auto contour = kickdyn::nao::rightSoleFrontContour<double>();
  CHECK_THAT(contour.controlPoints(), kickdyn::test::IsApprox(fit.points, 1e-12));
  CHECK(contour.velocity(0.0).y() == 0.0);
  CHECK(contour.velocity(1.0).y() == 0.0);
  // Every outline point within 1.21 mm of the curve (the header's figure); the 2013 contour is 7 mm off.
  CHECK(largestDistance(contour, front) == Approx(1.205).margin(2e-3));
  CHECK(largestDistance(kickdyn::nao::rightFootFrontContour<double>(), front) > 6.5);
  // The 50° contact point (tangent ⟂ d): 3.0 mm from the outline's vertex (87.65, 31.48) mm, the contour's normal
  // there is d by construction.
  const Eigen::Vector2d d(std::cos(50 * M_PI / 180), std::sin(50 * M_PI / 180));
  double t = 0;
  REQUIRE(kickdyn::foremostContactParameter(contour, d, t) == kickdyn::Status::Ok);
  CHECK((contour.position(t) * 1e3 - Eigen::Vector2d(87.65, 31.48)).norm() == Approx(2.98).margin(0.01));
  CHECK(std::abs(contour.velocity(t).normalized().dot(d)) < 1e-12);
  // The engine's geometry takes this contour; the trajectory's (the paper's) keeps B-Human's 2013 one.
  CHECK(kickdyn::nao::engineKickGeometry<double>().foot_contour.controlPoints() == contour.controlPoints());
  CHECK(kickdyn::nao::kickGeometry<double>().foot_contour.controlPoints() ==
        kickdyn::nao::rightFootFrontContour<double>().controlPoints());
}

TEST_CASE("NAO 2013 front contour is the documented least-squares fit", "[nao][kick]") {
  const ContourFit fit = fitContour(kMeasured2013);
  CHECK(fit.rms == Approx(1.185).margin(5e-4));
  CHECK(fit.max == Approx(1.861).margin(5e-4));
  const auto contour = kickdyn::nao::rightFootFrontContour<double>();
  CHECK_THAT(contour.controlPoints(), kickdyn::test::IsApprox(fit.points, 1e-12));
  CHECK(contour.velocity(0.0).y() == 0.0);
  CHECK(contour.velocity(1.0).y() == 0.0);
}

TEMPLATE_TEST_CASE("NAO kick geometry validates and mirrors", "[nao][kick]", float, double) {
  using Scalar = TestType;
  const auto right = kickdyn::nao::kickGeometry<Scalar>();
  REQUIRE_NOTHROW(right.validate());
  const auto left = right.forFoot(kickdyn::KickFoot::Left);
  REQUIRE_NOTHROW(left.validate());
  CHECK(left.kick_hip.y() == -right.kick_hip.y());
  CHECK(left.start.y() == -right.start.y());
  CHECK(left.foot_contour.controlPoints().row(1) == -right.foot_contour.controlPoints().row(1));
  CHECK(left.foot_contour.controlPoints().row(0) == right.foot_contour.controlPoints().row(0));
  CHECK(right.lambda1 + right.lambda2 > Scalar(kickdyn::nao::kBallDiameter));
  // The engine's geometry: the ball segment still starts outside the ball (b puts the contact point on the ball's
  // centre) and goes past b; the support-leg margin keeps the two soles the foot clearance apart beside each other
  // (inner edges from the sole outline: the left sole's smallest y, mirrored for the right). The rest as above.
  const auto engine = kickdyn::nao::engineKickGeometry<Scalar>();
  REQUIRE_NOTHROW(engine.validate());
  CHECK(engine.lambda1 > Scalar(kickdyn::nao::kBallDiameter / 2));
  CHECK(engine.lambda2 > Scalar(0));
  double inner_edge = 0;
  for (const auto& point : kickdyn::nao::soleOutline<double>(kickdyn::nao::Side::Left)) {
    inner_edge = std::max(inner_edge, -point.y());
  }
  CHECK(static_cast<double>(engine.support_leg_margin) >= 2 * inner_edge + static_cast<double>(engine.foot_clearance));
  CHECK(engine.kick_hip == right.kick_hip);
  CHECK(engine.max_reach == right.max_reach);
  CHECK(engine.foot_clearance == right.foot_clearance);
  auto bad = right;
  bad.max_reach = Scalar(-1);
  CHECK_THROWS_AS(bad.validate(), std::invalid_argument);
  bad = right;
  bad.start.z() = Scalar(-1);
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("start"));
  // The foot clearance: the NAO's ankle height as the "low" bound, a negative clearance refused.
  CHECK(right.foot_clearance_height == Scalar(kickdyn::nao::kFootHeight));
  CHECK(right.foot_clearance > Scalar(0));
  bad = right;
  bad.foot_clearance = Scalar(-0.001);
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("foot_clearance"));
  CHECK_FALSE(bad.plausible());
  // The strike circle's centre shift mirrors with the rest.
  auto shifted = right;
  shifted.strike_centre_shift = typename kickdyn::KickGeometry<Scalar>::Vector2(Scalar(0.01), Scalar(0.02));
  CHECK(shifted.mirrored().strike_centre_shift.y() == -shifted.strike_centre_shift.y());
  CHECK(shifted.mirrored().strike_centre_shift.x() == shifted.strike_centre_shift.x());
}
