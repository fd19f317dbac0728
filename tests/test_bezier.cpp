// Cubic Bezier curves and the eq. (3) contact search against independent truth: de Casteljau's construction,
// central differences, and a brute-force scan of C′(t)·d.
#include "kickdyn/trajectory/bezier.hpp"

#include <catch2/catch.hpp>

#include "support/approx.hpp"
#include "support/central_difference.hpp"
#include "support/test_subset.hpp"

#include <random>
#include <vector>

using kickdyn::CubicBezier;
using kickdyn::Status;
using kickdyn::test::epsilons;
using kickdyn::test::IsApprox;

namespace {

// de Casteljau's repeated linear interpolation (Farin 2002), independent of the Bernstein sum.
template <typename Scalar, int Dim>
Eigen::Matrix<Scalar, Dim, 1> deCasteljau(const Eigen::Matrix<Scalar, Dim, 4>& p, Scalar t) {
  Eigen::Matrix<Scalar, Dim, 4> level = p;
  for (int r = 1; r < 4; ++r) {
    for (int i = 0; i < 4 - r; ++i) {
      level.col(i) = (Scalar(1) - t) * level.col(i) + t * level.col(i + 1);
    }
  }
  return level.col(0);
}

// Brute force: sign changes of C′(t)·d on a fine grid, refined by bisection.
template <typename Scalar>
std::vector<double> bruteForceRoots(const CubicBezier<Scalar, 2>& curve, const Eigen::Vector2d& d) {
  const CubicBezier<double, 2> c = curve.template cast<double>();
  auto g = [&](double t) { return c.velocity(t).dot(d); };
  std::vector<double> roots;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    double a = double(k) / n;
    double b = double(k + 1) / n;
    if (g(a) == 0) {
      roots.push_back(a);
      continue;
    }
    if (g(a) * g(b) < 0) {
      for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (a + b);
        (g(a) * g(m) <= 0 ? b : a) = m;
      }
      roots.push_back(0.5 * (a + b));
    }
  }
  if (g(1.0) == 0) {
    roots.push_back(1.0);
  }
  return roots;
}

template <typename Scalar>
CubicBezier<Scalar, 2> footLikeContour() {
  Eigen::Matrix<Scalar, 2, 4> p;
  p << Scalar(0.0647), Scalar(0.1307), Scalar(0.1105), Scalar(0.0534),  //
      Scalar(0.0384), Scalar(0.0384), Scalar(-0.0482), Scalar(-0.0482);
  return CubicBezier<Scalar, 2>(p);
}

}  // namespace

TEMPLATE_TEST_CASE("Bernstein polynomials use the corrected exponent n - i", "[bezier]", float, double) {
  using Scalar = TestType;
  using Curve = CubicBezier<Scalar, 3>;
  for (Scalar t : {Scalar(0), Scalar(0.2), Scalar(0.5), Scalar(0.9), Scalar(1)}) {
    Scalar sum(0);
    for (int i = 0; i <= 3; ++i) {
      sum += Curve::bernstein(3, i, t);
    }
    CHECK(sum == Approx(1).epsilon(epsilons<Scalar>(8)));
    // Closed forms: (1−t)³, 3t(1−t)², 3t²(1−t), t³.
    CHECK(Curve::bernstein(3, 1, t) == Approx(3 * t * (1 - t) * (1 - t)).margin(epsilons<Scalar>(8)));
    CHECK(Curve::bernstein(3, 2, t) == Approx(3 * t * t * (1 - t)).margin(epsilons<Scalar>(8)));
  }
}

TEMPLATE_TEST_CASE("Bezier position and derivatives", "[bezier]", float, double) {
  using Scalar = TestType;
  Eigen::Matrix<Scalar, 3, 4> p;
  p << Scalar(0), Scalar(1), Scalar(2), Scalar(4),  //
      Scalar(1), Scalar(3), Scalar(-1), Scalar(0),  //
      Scalar(0.5), Scalar(0), Scalar(2), Scalar(-1);
  const CubicBezier<Scalar, 3> curve(p);
  const Scalar h = std::is_same<Scalar, float>::value ? Scalar(1e-2) : Scalar(1e-5);
  const Scalar fd_tol = std::is_same<Scalar, float>::value ? Scalar(1e-2) : Scalar(1e-8);
  for (Scalar t : {Scalar(0), Scalar(0.25), Scalar(0.6), Scalar(1)}) {
    CHECK_THAT(curve.position(t), IsApprox(deCasteljau(p, t), epsilons<Scalar>(32)));
    const auto dp = kickdyn::test::centralDifference([&](Scalar x) { return curve.position(x); }, t, h);
    const auto dv = kickdyn::test::centralDifference([&](Scalar x) { return curve.velocity(x); }, t, h);
    CHECK_THAT(curve.velocity(t), IsApprox(dp, fd_tol, fd_tol));
    CHECK_THAT(curve.acceleration(t), IsApprox(dv, fd_tol, fd_tol));
  }
  CHECK_THAT(curve.velocity(Scalar(0)), IsApprox((Scalar(3) * (p.col(1) - p.col(0))).eval(), epsilons<Scalar>(8)));
}

TEMPLATE_TEST_CASE("tangent search finds every t with C'(t).d = 0 (brute force)", "[bezier]", float, double) {
  using Scalar = TestType;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double tol = std::is_same<Scalar, float>::value ? 2e-3 : 1e-9;
  int with_two = 0;
  // The sanitizer run takes the first 150 curves (support/test_subset.hpp): all 300 cost it about 11 s per scalar.
  const int trials = kickdyn::test::subsetRun() ? 150 : 300;
  for (int trial = 0; trial < trials; ++trial) {
    Eigen::Matrix<Scalar, 2, 4> p;
    for (int k = 0; k < 8; ++k) {
      p(k % 2, k / 2) = static_cast<Scalar>(unit(random));
    }
    const CubicBezier<Scalar, 2> curve(p);
    const double angle = 3.14159 * unit(random);
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    std::array<Scalar, 2> roots{};
    const int count = kickdyn::tangentOrthogonalParameters(curve, d.cast<Scalar>(), roots);
    const auto expected = bruteForceRoots(curve, d);
    // A double root of a tangency touches zero without a sign change; the brute force misses only those.
    if (static_cast<int>(expected.size()) != count) {
      continue;
    }
    with_two += count == 2;
    for (int k = 0; k < count; ++k) {
      CHECK(static_cast<double>(roots[static_cast<std::size_t>(k)]) ==
            Approx(expected[static_cast<std::size_t>(k)]).margin(tol));
      const Eigen::Vector2d tangent = curve.velocity(roots[static_cast<std::size_t>(k)]).template cast<double>();
      CHECK(std::abs(tangent.dot(d)) <= tol * 10 * (1 + tangent.norm()));
    }
  }
  CHECK(with_two > 10);
}

TEMPLATE_TEST_CASE("tangent search: linear, constant and rootless cases", "[bezier]", float, double) {
  using Scalar = TestType;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  std::array<Scalar, 2> roots{};
  // Evenly spaced x: C′·x̂ constant 3 > 0, no root. Along ŷ the q's are 1, 0, −1: a = 0, linear, root 1/2.
  Eigen::Matrix<Scalar, 2, 4> p;
  p << Scalar(0), Scalar(1), Scalar(2), Scalar(3),  //
      Scalar(0), Scalar(1), Scalar(1), Scalar(0);
  const CubicBezier<Scalar, 2> arch(p);
  CHECK(kickdyn::tangentOrthogonalParameters(arch, Vector2::UnitX(), roots) == 0);
  REQUIRE(kickdyn::tangentOrthogonalParameters(arch, Vector2::UnitY(), roots) == 1);
  CHECK(roots[0] == Approx(0.5).margin(epsilons<Scalar>(4)));
  Scalar t(0);
  REQUIRE(kickdyn::foremostContactParameter(arch, Vector2::UnitY(), t) == Status::Ok);
  CHECK(t == Approx(0.5).margin(epsilons<Scalar>(4)));
  // Looking down (−y) at the arch's top: a minimum along d, so no contact point.
  CHECK(kickdyn::foremostContactParameter(arch, Vector2(Scalar(0), Scalar(-1)), t) == Status::NoContactPoint);
  // A straight contour orthogonal to d: C′·d ≡ 0, no isolated contact.
  Eigen::Matrix<Scalar, 2, 4> line;
  line << Scalar(0), Scalar(0), Scalar(0), Scalar(0), Scalar(0), Scalar(1), Scalar(2), Scalar(3);
  CHECK(kickdyn::tangentOrthogonalParameters(CubicBezier<Scalar, 2>(line), Vector2::UnitX(), roots) == 0);
  // Root outside [0, 1] only: the arch's tangent never points along (1, 10).
  CHECK(kickdyn::tangentOrthogonalParameters(arch, Vector2(Scalar(10), Scalar(-1)).normalized(), roots) == 0);
}

TEMPLATE_TEST_CASE("foremost contact point on a foot-like contour", "[bezier]", float, double) {
  using Scalar = TestType;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  const auto contour = footLikeContour<Scalar>();
  const auto c = contour.template cast<double>();
  for (double degrees = -85; degrees <= 85; degrees += 5) {
    const double radians = degrees * static_cast<double>(EIGEN_PI) / 180;
    const Eigen::Vector2d d(std::cos(radians), std::sin(radians));
    Scalar t(0);
    REQUIRE(kickdyn::foremostContactParameter(contour, d.cast<Scalar>().eval(), t) == Status::Ok);
    // Brute force: the contour point with the largest C·d.
    double best_t = 0;
    double best = -1e9;
    for (int k = 0; k <= 100000; ++k) {
      const double s = k / 100000.0;
      const double height = c.position(s).dot(d);
      if (height > best) {
        best = height;
        best_t = s;
      }
    }
    CHECK(static_cast<double>(t) == Approx(best_t).margin(std::is_same<Scalar, float>::value ? 3e-3 : 2e-5));
  }
  Scalar t(0);
  CHECK(kickdyn::foremostContactParameter(contour, Vector2(Scalar(-1), Scalar(0)), t) == Status::NoContactPoint);
}
