// Spatial algebra against the explicit 6×6 matrices of Featherstone 2008, Ch. 2, in float and double.
#include <catch2/catch.hpp>

#include "kickdyn/spatial/force.hpp"
#include "kickdyn/spatial/inertia.hpp"
#include "kickdyn/spatial/motion.hpp"
#include "kickdyn/spatial/sin_cos.hpp"
#include "kickdyn/spatial/symmetric_matrix3.hpp"
#include "kickdyn/spatial/transform.hpp"
#include "support/approx.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace {

template <typename Scalar>
struct RandomSpatial {
  std::mt19937 rng{42};
  std::uniform_real_distribution<double> uniform{-1.0, 1.0};
  Eigen::Matrix<Scalar, 6, 1> vector6() {
    Eigen::Matrix<Scalar, 6, 1> v;
    for (int i = 0; i < 6; ++i) {
      v(i) = static_cast<Scalar>(uniform(rng));
    }
    return v;
  }
  Eigen::Matrix<Scalar, 3, 1> vector3() { return vector6().template head<3>(); }
  kickdyn::PluckerTransform<Scalar> transform() {
    const Eigen::Quaterniond q(uniform(rng), uniform(rng), uniform(rng), uniform(rng));
    return {q.normalized().toRotationMatrix().cast<Scalar>(), vector3()};
  }
  kickdyn::SpatialInertia<Scalar> inertia() {
    const Eigen::Matrix<Scalar, 3, 1> d = vector3().cwiseAbs() + Eigen::Matrix<Scalar, 3, 1>::Constant(Scalar(0.1));
    const Eigen::Matrix<Scalar, 3, 3> r = transform().rotation;
    const Eigen::Matrix<Scalar, 3, 3> about_com =
        r * Eigen::Matrix<Scalar, 3, 1>(d(1) + d(2), d(0) + d(2), d(0) + d(1)).asDiagonal() * r.transpose();
    return kickdyn::SpatialInertia<Scalar>::fromCom(Scalar(1.5), vector3(), about_com);
  }
};

}  // namespace

TEMPLATE_TEST_CASE("cross products equal their 6x6 matrices", "[spatial]", float, double) {
  using kickdyn::test::IsApprox;
  RandomSpatial<TestType> random;
  const TestType tol = kickdyn::test::epsilons<TestType>(50);
  for (int trial = 0; trial < 10; ++trial) {
    const auto m1 = random.vector6();
    const auto m2 = random.vector6();
    const auto f = random.vector6();
    CHECK_THAT(kickdyn::crossMotion(m1, m2), IsApprox((kickdyn::crossMotionMatrix(m1) * m2).eval(), tol));
    CHECK_THAT(kickdyn::crossForce(m1, f), IsApprox((kickdyn::crossForceMatrix(m1) * f).eval(), tol));
    // Duality: (m × m₂)·f = −m₂·(m ×* f).
    CHECK(kickdyn::crossMotion(m1, m2).dot(f) == Approx(-m2.dot(kickdyn::crossForce(m1, f))).margin(tol));
  }
}

TEMPLATE_TEST_CASE("transforms act like Featherstone's Plücker matrices", "[spatial]", float, double) {
  using kickdyn::test::IsApprox;
  using Matrix6 = Eigen::Matrix<TestType, 6, 6>;
  RandomSpatial<TestType> random;
  const TestType tol = kickdyn::test::epsilons<TestType>(200);
  for (int trial = 0; trial < 10; ++trial) {
    const auto a_X_b = random.transform();
    const auto b_X_c = random.transform();
    const Matrix6 x = a_X_b.motionMatrix();
    const Matrix6 x_force = x.inverse().transpose();
    const auto m = random.vector6();
    const auto f = random.vector6();
    CHECK_THAT(a_X_b.applyToMotion(m), IsApprox((x * m).eval(), tol));
    CHECK_THAT(a_X_b.applyToForce(f), IsApprox((x_force * f).eval(), tol));
    CHECK_THAT((a_X_b * b_X_c).motionMatrix(), IsApprox((x * b_X_c.motionMatrix()).eval(), tol));
    CHECK_THAT(a_X_b.inverse().motionMatrix(), IsApprox(x.inverse().eval(), tol));
    // Inertia: I_a = X* I_b X⁻¹ (Featherstone 2008, eq. (2.66)).
    const auto inertia = random.inertia();
    const Matrix6 expected = x_force * inertia.matrix() * x.inverse();
    CHECK_THAT(a_X_b.applyToInertia(inertia).matrix(), IsApprox(expected, tol));
  }
}

TEMPLATE_TEST_CASE("spatial inertia: product, COM form, rate", "[spatial]", float, double) {
  using kickdyn::test::IsApprox;
  RandomSpatial<TestType> random;
  const TestType tol = kickdyn::test::epsilons<TestType>(200);
  for (int trial = 0; trial < 10; ++trial) {
    const auto inertia = random.inertia();
    const auto v = random.vector6();
    CHECK_THAT(inertia * v, IsApprox((inertia.matrix() * v).eval(), tol));
    const auto round_trip =
        kickdyn::SpatialInertia<TestType>::fromCom(inertia.mass, inertia.com(), inertia.inertiaAboutCom());
    CHECK_THAT(round_trip.matrix(), IsApprox(inertia.matrix(), tol));
    // İ = v×* I − I v× (Carpentier & Mansard 2018) and it is the time derivative of the moving body's inertia.
    const Eigen::Matrix<TestType, 6, 6> rate_matrix =
        kickdyn::crossForceMatrix(v) * inertia.matrix() - inertia.matrix() * kickdyn::crossMotionMatrix(v);
    CHECK_THAT(inertia.rate(v).matrix(), IsApprox(rate_matrix, tol));
  }
}

TEMPLATE_TEST_CASE("symmetric 3x3: product, rotations, shift of the reference point", "[spatial]", float, double) {
  using kickdyn::test::IsApprox;
  using Matrix3 = Eigen::Matrix<TestType, 3, 3>;
  using Vector3 = Eigen::Matrix<TestType, 3, 1>;
  RandomSpatial<TestType> random;
  const TestType tol = kickdyn::test::epsilons<TestType>(200);
  for (int trial = 0; trial < 10; ++trial) {
    const auto inertia = random.inertia();
    const auto m = kickdyn::SymmetricMatrix3<TestType>::fromMatrix(inertia.rotational);
    CHECK_THAT(m.matrix(), IsApprox(inertia.rotational, tol));
    const Vector3 x = random.vector3();
    CHECK_THAT((m * x).eval(), IsApprox((inertia.rotational * x).eval(), tol));
    const TestType angle = static_cast<TestType>(3.0 * random.uniform(random.rng));
    const TestType c = std::cos(angle);
    const TestType s = std::sin(angle);
    const Matrix3 rz = kickdyn::rotationAbout(Vector3::UnitZ().eval(), angle);
    CHECK_THAT(m.rotatedAboutZ(c, s, c * c - s * s, TestType(2) * c * s).matrix(),
               IsApprox((rz * inertia.rotational * rz.transpose()).eval(), tol));
    const Matrix3 r = random.transform().rotation;
    CHECK_THAT(m.rotated(r).matrix(), IsApprox((r * inertia.rotational * r.transpose()).eval(), tol));
    // Parallel axes: the same body's inertia about the point −r, from its COM form (Featherstone 2008, eq. (2.63)).
    const Vector3 lever = random.vector3();
    const auto moved = kickdyn::SpatialInertia<TestType>::fromCom(inertia.mass, (inertia.com() + lever).eval(),
                                                                  inertia.inertiaAboutCom());
    const Vector3 k = inertia.first_moment + (TestType(0.5) * inertia.mass) * lever;
    CHECK_THAT(m.shifted(k, lever).matrix(), IsApprox(moved.rotational, tol));
  }
}

TEST_CASE("inertia rate is the time derivative of a moving body's inertia", "[spatial]") {
  using kickdyn::test::IsApprox;
  RandomSpatial<double> random;
  const auto body = random.inertia();
  const auto v = random.vector6();
  // Moving with the constant spatial velocity v for a time t, to first order: rotation by ω t, translation v_O t.
  // The O(t²) error of that step is even in t and cancels in the central difference.
  auto moved = [&](double t) {
    const Eigen::Vector3d w = v.head<3>();
    const kickdyn::PluckerTransform<double> x{kickdyn::rotationAbout<double>(w.normalized(), w.norm() * t),
                                              v.tail<3>() * t};
    return x.applyToInertia(body);
  };
  const double h = 1e-5;
  const Eigen::Matrix<double, 6, 6> numeric = (moved(h).matrix() - moved(-h).matrix()) / (2 * h);
  CHECK_THAT(body.rate(v).matrix(), IsApprox(numeric, 1e-7, 1e-7));
}

TEMPLATE_TEST_CASE("rotationAbout matches Eigen's AngleAxis", "[spatial]", float, double) {
  using kickdyn::test::IsApprox;
  RandomSpatial<TestType> random;
  const Eigen::Matrix<TestType, 3, 1> axis = random.vector3().normalized();
  const TestType angle = TestType(0.7);
  CHECK_THAT(kickdyn::rotationAbout(axis, angle),
             IsApprox(Eigen::AngleAxis<TestType>(angle, axis).toRotationMatrix(), kickdyn::test::epsilons<TestType>(20)));
}

TEST_CASE("sinCos in double agrees with the C library to about an ulp", "[spatial]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-40.0, 40.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    double angle = uniform(rng);
    if (i % 5 == 0) {
      angle *= 1e-4;  // small angles
    } else if (i % 5 == 1) {
      angle = (i % 97 - 48) * 1.5707963267948966 + angle * 1e-12;  // next to multiples of π/2
    }
    double s = 0.0;
    double c = 0.0;
    kickdyn::sinCos(angle, s, c);
    worst = std::max({worst, std::abs(s - std::sin(angle)), std::abs(c - std::cos(angle))});
  }
  CHECK(worst <= 2.3e-16);
  for (double large : {1e6, -3e7, std::numeric_limits<double>::infinity()}) {
    double s = 0.0;
    double c = 0.0;
    kickdyn::sinCos(large, s, c);
    CHECK((s == std::sin(large) || (std::isnan(s) && std::isnan(std::sin(large)))));
    CHECK((c == std::cos(large) || (std::isnan(c) && std::isnan(std::cos(large)))));
  }
  float sf = 0.0f;
  float cf = 0.0f;
  kickdyn::sinCos(0.5f, sf, cf);
  CHECK(sf == std::sin(0.5f));
  CHECK(cf == std::cos(0.5f));
}
