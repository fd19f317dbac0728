// Tests of KalmanFilter (square-root form) against independent truth: a textbook dense covariance-form recursion
// with the Joseph update in long double (a second algorithm), closed forms (scalar Riccati equation, weighted mean,
// least squares), the filtering Riccati equation at the steady state, the consistency of a simulation with known
// noise (NEES and NIS against chi-square bounds), and its refusals; and of CommandDelayBuffer.
// Sizes are few on purpose (N = 1, 2, 3, 6; M = 1, 2, 3): each one is compiled for float and double.
#include <catch2/catch.hpp>

#include "kickdyn/estimation/command_delay_buffer.hpp"
#include "kickdyn/estimation/kalman_filter.hpp"
#include "support/approx.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

using kickdyn::CommandDelayBuffer;
using kickdyn::KalmanFilter;
using kickdyn::Status;
using kickdyn::test::IsApprox;

namespace {

using Real = long double;

template <typename Scalar, int N>
bool bitIdentical(const KalmanFilter<Scalar, N>& a, const KalmanFilter<Scalar, N>& b) {
  return std::memcmp(a.state().data(), b.state().data(), sizeof(Scalar) * N) == 0 &&
         std::memcmp(a.covarianceFactor().data(), b.covarianceFactor().data(), sizeof(Scalar) * N * N) == 0;
}

template <typename Scalar>
Eigen::Matrix<Scalar, 1, 1> scalarMatrix(double value) {
  return Eigen::Matrix<Scalar, 1, 1>(static_cast<Scalar>(value));
}

using RealMatrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
using RealVector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

template <typename Derived>
RealMatrix real(const Eigen::MatrixBase<Derived>& matrix) {
  return matrix.template cast<Real>();
}

// The textbook filter (Simon 2006, Sect. 5.1) with the Joseph-form update, dense, in long double, dynamic sizes
// (one instantiation for every test).
struct DenseKalman {
  RealVector x;
  RealMatrix p;

  void predict(const RealMatrix& f, const RealMatrix& q) {
    x = (f * x).eval();
    p = (f * p * f.transpose() + q).eval();
  }
  void update(const RealVector& z, const RealMatrix& h, const RealMatrix& r) {
    const RealMatrix s = h * p * h.transpose() + r;
    const RealMatrix k = p * h.transpose() * s.inverse();
    x = (x + k * (z - h * x)).eval();
    const RealMatrix i_kh = RealMatrix::Identity(p.rows(), p.cols()) - k * h;
    p = (i_kh * p * i_kh.transpose() + k * r * k.transpose()).eval();
  }
};

// max |P_ij − P*_ij| / sqrt(P*_ii P*_jj): the error relative to the standard deviations, meaningful across decades.
template <typename Scalar, int N>
double normalisedCovarianceError(const KalmanFilter<Scalar, N>& filter, const RealMatrix& truth) {
  const RealMatrix p = real(filter.covariance());
  double worst = 0.0;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      const Real scale = std::sqrt(truth(i, i) * truth(j, j));
      worst = std::max(worst, static_cast<double>(std::abs(p(i, j) - truth(i, j)) / scale));
    }
  }
  return worst;
}

// max |x_i − x*_i| / σ*_i: the state error in units of its own standard deviation.
template <typename Scalar, int N>
double normalisedStateError(const KalmanFilter<Scalar, N>& filter, const DenseKalman& truth) {
  const RealVector x = real(filter.state());
  double worst = 0.0;
  for (int i = 0; i < N; ++i) {
    worst = std::max(worst, static_cast<double>(std::abs(x(i) - truth.x(i)) / std::sqrt(truth.p(i, i))));
  }
  return worst;
}

template <typename Scalar, int N>
bool factorIsLowerWithPositiveDiagonal(const KalmanFilter<Scalar, N>& filter) {
  const auto& l = filter.covarianceFactor();
  return l.template triangularView<Eigen::StrictlyUpper>().toDenseMatrix().isZero(0) &&
         l.diagonal().minCoeff() > Scalar(0);
}

}  // namespace

TEMPLATE_TEST_CASE("scalar random walk reaches the steady-state gain of the scalar Riccati equation", "[kalman]",
                   float, double) {
  using Scalar = TestType;
  const double q = 0.01;
  const double r = 0.5;
  // Prior variance at steady state: P⁻ = P⁻ r / (P⁻ + r) + q ⇔ P⁻² − q P⁻ − q r = 0.
  const double prior = 0.5 * (q + std::sqrt(q * q + 4.0 * q * r));
  const double gain = prior / (prior + r);
  const double posterior = prior * r / (prior + r);

  KalmanFilter<Scalar, 1> filter;
  REQUIRE(filter.reset(scalarMatrix<Scalar>(0.0), scalarMatrix<Scalar>(10.0)) == Status::Ok);
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int k = 0; k < 400; ++k) {
    REQUIRE(filter.predict(scalarMatrix<Scalar>(1.0), scalarMatrix<Scalar>(q)) == Status::Ok);
    const Scalar before = filter.state()(0);
    const Scalar z = static_cast<Scalar>(noise(random));
    REQUIRE(filter.update(Eigen::Matrix<Scalar, 1, 1>(z), scalarMatrix<Scalar>(1.0), scalarMatrix<Scalar>(r)) ==
            Status::Ok);
    if (k == 399) {
      const double applied_gain = static_cast<double>((filter.state()(0) - before) / (z - before));
      CHECK(applied_gain == Approx(gain).epsilon(1e-4));
    }
  }
  CHECK(static_cast<double>(filter.covariance()(0, 0)) == Approx(posterior).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("a constant state's estimate is the precision-weighted mean", "[kalman]", float, double) {
  using Scalar = TestType;
  const double prior_mean = 2.0;
  const double prior_variance = 4.0;
  KalmanFilter<Scalar, 1> filter;
  REQUIRE(filter.reset(scalarMatrix<Scalar>(prior_mean), scalarMatrix<Scalar>(prior_variance)) == Status::Ok);
  double weighted_sum = prior_mean / prior_variance;
  double precision = 1.0 / prior_variance;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> value(-1.0, 3.0);
  std::uniform_real_distribution<double> variance(0.1, 2.0);
  for (int k = 0; k < 50; ++k) {
    const double z = value(random);
    const double r = variance(random);
    REQUIRE(filter.predict(scalarMatrix<Scalar>(1.0), scalarMatrix<Scalar>(0.0)) == Status::Ok);
    REQUIRE(filter.update(scalarMatrix<Scalar>(z), scalarMatrix<Scalar>(1.0), scalarMatrix<Scalar>(r)) ==
            Status::Ok);
    weighted_sum += static_cast<double>(static_cast<Scalar>(z)) / static_cast<double>(static_cast<Scalar>(r));
    precision += 1.0 / static_cast<double>(static_cast<Scalar>(r));
  }
  const double tolerance = std::is_same<Scalar, float>::value ? 1e-5 : 1e-12;
  CHECK(static_cast<double>(filter.state()(0)) == Approx(weighted_sum / precision).epsilon(tolerance));
  CHECK(static_cast<double>(filter.covariance()(0, 0)) == Approx(1.0 / precision).epsilon(tolerance));
}

TEMPLATE_TEST_CASE("a line's offset and slope equal the regularised least-squares solution", "[kalman]", float,
                   double) {
  using Scalar = TestType;
  using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
  const Eigen::Matrix2d prior_covariance = Eigen::Vector2d(9.0, 4.0).asDiagonal();
  const Eigen::Vector2d prior_mean(0.5, -0.2);
  KalmanFilter<Scalar, 2> filter;
  REQUIRE(filter.reset(prior_mean.cast<Scalar>(), prior_covariance.cast<Scalar>()) == Status::Ok);
  // Normal equations of min (x − x₀)ᵀP₀⁻¹(x − x₀) + Σ (z_k − h_k x)² / r, solved independently.
  Eigen::Matrix2d information = prior_covariance.inverse();
  Eigen::Vector2d information_vector = information * prior_mean;
  const double r = 0.04;
  std::mt19937 random(11);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (int k = 0; k < 30; ++k) {
    const double t = 0.1 * k;
    const Eigen::RowVector2d h(1.0, t);
    const double z = 1.0 + 0.7 * t + noise(random);
    REQUIRE(filter.predict(Matrix2::Identity(), Matrix2::Zero()) == Status::Ok);
    REQUIRE(filter.update(Eigen::Matrix<Scalar, 1, 1>(static_cast<Scalar>(z)), h.cast<Scalar>(),
                          scalarMatrix<Scalar>(r)) == Status::Ok);
    information += h.transpose() * h / r;
    information_vector += h.transpose() * z / r;
  }
  const Eigen::Vector2d least_squares = information.ldlt().solve(information_vector);
  const double tolerance = std::is_same<Scalar, float>::value ? 1e-4 : 1e-11;
  CHECK_THAT(filter.state().template cast<double>().eval(), IsApprox(least_squares, tolerance, tolerance));
  CHECK_THAT(filter.covariance().template cast<double>().eval(),
             IsApprox(information.inverse(), tolerance, tolerance));
}

TEMPLATE_TEST_CASE("one update equals the textbook Joseph form and the short form when well conditioned",
                   "[kalman]", float, double) {
  using Scalar = TestType;
  constexpr int N = 6;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  auto randomMatrix = [&](Eigen::Index rows, Eigen::Index cols) {
    return Eigen::MatrixXd::NullaryExpr(rows, cols, [&](Eigen::Index, Eigen::Index) { return uniform(random); })
        .eval();
  };
  const Eigen::MatrixXd a = randomMatrix(N, N);
  const Eigen::MatrixXd p0 = a * a.transpose() + Eigen::MatrixXd::Identity(N, N);
  const Eigen::MatrixXd h = randomMatrix(2, N);
  const Eigen::Matrix2d r = (Eigen::Matrix2d() << 0.3, 0.1, 0.1, 0.5).finished();  // correlated noise
  const Eigen::VectorXd x0 = randomMatrix(N, 1);
  const Eigen::Vector2d z(1.0, -1.0);

  KalmanFilter<Scalar, N> filter;
  REQUIRE(filter.reset(Eigen::Matrix<Scalar, N, 1>(x0.cast<Scalar>()),
                       Eigen::Matrix<Scalar, N, N>(p0.cast<Scalar>())) == Status::Ok);
  REQUIRE(filter.update(Eigen::Matrix<Scalar, 2, 1>(z.cast<Scalar>()), Eigen::Matrix<Scalar, 2, N>(h.cast<Scalar>()),
                        Eigen::Matrix<Scalar, 2, 2>(r.cast<Scalar>())) == Status::Ok);

  // Short form in double: K = P Hᵀ (H P Hᵀ + R)⁻¹, x⁺ = x + K (z − H x), P⁺ = (I − K H) P.
  const Eigen::MatrixXd k = p0 * h.transpose() * (h * p0 * h.transpose() + r).inverse();
  const Eigen::VectorXd x_short = x0 + k * (z - h * x0);
  const Eigen::MatrixXd p_short = (Eigen::MatrixXd::Identity(N, N) - k * h) * p0;
  const double tolerance = std::is_same<Scalar, float>::value ? 1e-5 : 1e-13;
  CHECK_THAT(Eigen::VectorXd(filter.state().template cast<double>()), IsApprox(x_short, tolerance, tolerance));
  CHECK_THAT(Eigen::MatrixXd(filter.covariance().template cast<double>()), IsApprox(p_short, tolerance, tolerance));
  CHECK(filter.covariance() == filter.covariance().transpose());
  CHECK(factorIsLowerWithPositiveDiagonal(filter));
}

TEMPLATE_TEST_CASE("stiff joint filters with Wenk's noise scale follow the long-double textbook recursion",
                   "[kalman]", float, double) {
  using Scalar = TestType;
  constexpr int N = 6;
  using MatrixN = Eigen::Matrix<Scalar, N, N>;
  // Two constant-acceleration joints (T = 10 ms, Wenk's σ per cycle) measured in angle, plus a precise rate
  // measurement coupling both, like the gyro: P spans about 1e-12 … 3.
  MatrixN f = MatrixN::Identity();
  const Scalar t = Scalar(0.01);
  for (int i = 0; i < 2; ++i) {
    f(3 * i, 3 * i + 1) = t;
    f(3 * i, 3 * i + 2) = Scalar(0.5) * t * t;
    f(3 * i + 1, 3 * i + 2) = t;
  }
  Eigen::Matrix<Scalar, N, 1> q_diagonal;
  q_diagonal << Scalar(3e-10), Scalar(3e-14), Scalar(8e-17), Scalar(3e-10), Scalar(3e-14), Scalar(8e-17);
  const MatrixN q = q_diagonal.asDiagonal();
  Eigen::Matrix<Scalar, 3, N> h = Eigen::Matrix<Scalar, 3, N>::Zero();
  h(0, 0) = Scalar(1);
  h(1, 3) = Scalar(1);
  h(2, 1) = Scalar(0.8);
  h(2, 4) = Scalar(-0.6);
  const Eigen::Matrix<Scalar, 3, 3> r =
      Eigen::Matrix<Scalar, 3, 1>(Scalar(5.8e-7), Scalar(5.8e-7), Scalar(3e-10)).asDiagonal();
  Eigen::Matrix<Scalar, N, 1> p0_diagonal;
  p0_diagonal << Scalar(3e-4), Scalar(0.03), Scalar(3), Scalar(3e-4), Scalar(0.03), Scalar(3);
  KalmanFilter<Scalar, N> filter;
  REQUIRE(filter.reset(Eigen::Matrix<Scalar, N, 1>::Zero(), MatrixN(p0_diagonal.asDiagonal())) == Status::Ok);
  DenseKalman truth{RealVector::Zero(N), RealMatrix(real(p0_diagonal).asDiagonal())};

  std::mt19937 random(2);
  std::normal_distribution<double> noise(0.0, 1e-3);
  double worst_state = 0.0;
  double worst_covariance = 0.0;
  for (int k = 0; k < 2000; ++k) {
    REQUIRE(filter.predict(f, q) == Status::Ok);
    truth.predict(real(f), real(q));
    const Eigen::Matrix<Scalar, 3, 1> z(static_cast<Scalar>(noise(random)), static_cast<Scalar>(noise(random)),
                                        static_cast<Scalar>(1e-3 * noise(random)));
    REQUIRE(filter.update(z, h, r) == Status::Ok);
    truth.update(real(z), real(h), real(r));
    REQUIRE(filter.covariance() == filter.covariance().transpose());
    REQUIRE(factorIsLowerWithPositiveDiagonal(filter));
    worst_state = std::max(worst_state, normalisedStateError(filter, truth));
    worst_covariance = std::max(worst_covariance, normalisedCovarianceError(filter, truth.p));
  }
  INFO("worst state error " << worst_state << " σ, worst covariance error " << worst_covariance);
  const double state_tolerance = std::is_same<Scalar, float>::value ? 2e-3 : 1e-10;
  const double covariance_tolerance = std::is_same<Scalar, float>::value ? 2e-4 : 1e-11;
  CHECK(worst_state < state_tolerance);
  CHECK(worst_covariance < covariance_tolerance);
  // The range the factor form has to cope with (a property of the scenario, checked on the truth): P spans
  // more than ten decades over the run, beyond float's 1/ε ≈ 1.7e7 for a dense P.
  CHECK(truth.p.diagonal().minCoeff() < 1e-10L);  // P₀ had 3
}

namespace {

// The stabilising solution of the filtering Riccati equation X = F X Fᵀ − F X Hᵀ (H X Hᵀ + R)⁻¹ H X Fᵀ + Q (the
// steady-state prior covariance) by the structure-preserving doubling algorithm (Chu et al. 2004) on the dual
// LQR problem A = Fᵀ, G = Hᵀ R⁻¹ H, in long double: an algorithm independent of the filter's recursion.
RealMatrix steadyStatePriorCovariance(const RealMatrix& f, const RealMatrix& h, const RealMatrix& q,
                                      const RealMatrix& r) {
  const RealMatrix identity = RealMatrix::Identity(f.rows(), f.cols());
  RealMatrix a = f.transpose();
  RealMatrix g = h.transpose() * r.inverse() * h;
  RealMatrix x = q;
  for (int k = 0; k < 60; ++k) {
    const RealMatrix w = (identity + g * x).inverse();
    const RealMatrix a_next = a * w * a;
    const RealMatrix g_next = g + a * w * g * a.transpose();
    x = (x + a.transpose() * x * w * a).eval();
    a = a_next;
    g = g_next;
  }
  return x;
}

}  // namespace

TEMPLATE_TEST_CASE("the steady-state prior covariance solves the filtering Riccati equation", "[kalman]", float,
                   double) {
  using Scalar = TestType;
  // One joint of the estimator: constant acceleration, T = 10 ms, Wenk's σ per cycle, r = 5.82129e-7 rad².
  const double deg = 3.14159265358979323846 / 180.0;
  const double t = 0.01;
  Eigen::Matrix3d f;
  f << 1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0;
  const Eigen::Vector3d sigma(0.001 * deg, 1e-5 * deg, 5e-7 * deg);
  const Eigen::Matrix3d q = sigma.cwiseAbs2().asDiagonal();
  const Eigen::RowVector3d h(1.0, 0.0, 0.0);
  const Eigen::Matrix<double, 1, 1> r(5.82129e-7);
  const RealMatrix x = steadyStatePriorCovariance(real(f), real(h), real(q), real(r));
  // The solution solves the equation (normalised by the standard deviations): one textbook step maps it to itself.
  DenseKalman step{RealVector::Zero(3), x};
  step.update(RealVector::Zero(1), real(h), real(r));
  step.predict(real(f), real(q));
  const RealMatrix& riccati = step.p;
  double residual = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      residual = std::max(residual, static_cast<double>(std::abs(riccati(i, j) - x(i, j)) /
                                                        std::sqrt(x(i, i) * x(j, j))));
    }
  }
  INFO("normalised Riccati residual of the doubling solution " << residual);
  REQUIRE(residual < 1e-12);

  // The filter from Wenk's initial σ (1°, 10°/s, 100°/s²). Its slowest closed-loop pole is about 0.99983 per
  // cycle (a time constant of 6000 cycles), so 150000 cycles leave a transient far below the tolerances.
  KalmanFilter<Scalar, 3> filter;
  const Eigen::Vector3d p0(1.0 * deg, 10.0 * deg, 100.0 * deg);
  const Eigen::Matrix<Scalar, 3, 3> initial_covariance = p0.cwiseAbs2().cast<Scalar>().asDiagonal();
  REQUIRE(filter.reset(Eigen::Matrix<Scalar, 3, 1>::Zero(), initial_covariance) == Status::Ok);
  const Eigen::Matrix<Scalar, 3, 3> noise_factor = sigma.cast<Scalar>().asDiagonal();
  const Eigen::Matrix<Scalar, 3, 3> f_scalar = f.cast<Scalar>();
  const Eigen::Matrix<Scalar, 1, 3> h_scalar = h.cast<Scalar>();
  const Eigen::Matrix<Scalar, 1, 1> r_scalar = r.cast<Scalar>();
  const int steps = 150000;
  int refused = 0;
  for (int k = 0; k < steps; ++k) {
    refused += filter.predictWithNoiseFactor(f_scalar, noise_factor) == Status::Ok ? 0 : 1;
    if (k == steps - 1) {
      break;  // compare the prior
    }
    refused += filter.update(scalarMatrix<Scalar>(0.0), h_scalar, r_scalar) == Status::Ok ? 0 : 1;
  }
  REQUIRE(refused == 0);
  const double worst = normalisedCovarianceError(filter, x);
  INFO("normalised difference of the filter's prior to the steady state " << worst);
  CHECK(worst < (std::is_same<Scalar, float>::value ? 1e-3 : 1e-8));
}

TEMPLATE_TEST_CASE("a simulation with known noise is consistent: NEES and NIS within chi-square bounds", "[kalman]",
                   float, double) {
  using Scalar = TestType;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  // A constant-acceleration target, T = 0.1 s, process noise and position noise of known σ, seeded. The filter's
  // error after `steps` cycles is N(0, P) if the filter is right, so over independent runs the sum of
  // NEES = eᵀ P⁻¹ e is chi-square with 3·runs degrees of freedom and the sum of NIS = ν² / S with `runs`.
  const double t = 0.1;
  Eigen::Matrix3d f;
  f << 1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0;
  const Eigen::Vector3d sigma(0.01, 0.02, 0.05);
  const double measurement_sigma = 0.1;
  const Matrix3 noise_factor = sigma.cast<Scalar>().asDiagonal();
  const Eigen::Matrix<Scalar, 1, 3> h(Scalar(1), Scalar(0), Scalar(0));
  const Eigen::Matrix<Scalar, 1, 1> r(static_cast<Scalar>(measurement_sigma * measurement_sigma));
  const Eigen::Vector3d p0(1.0, 0.5, 0.2);
  const int runs = 400;
  const int steps = 60;
  std::mt19937 random(23);
  std::normal_distribution<double> unit(0.0, 1.0);
  double nees_sum = 0.0;
  double nis_sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    Eigen::Vector3d truth(p0(0) * unit(random), p0(1) * unit(random), p0(2) * unit(random));
    KalmanFilter<Scalar, 3> filter;
    REQUIRE(filter.reset(Vector3::Zero(), Matrix3(p0.cwiseAbs2().cast<Scalar>().asDiagonal())) == Status::Ok);
    for (int k = 0; k < steps; ++k) {
      truth = f * truth + Eigen::Vector3d(sigma(0) * unit(random), sigma(1) * unit(random), sigma(2) * unit(random));
      REQUIRE(filter.predictWithNoiseFactor(f.cast<Scalar>(), noise_factor) == Status::Ok);
      const double z = truth(0) + measurement_sigma * unit(random);
      if (k == steps - 1) {
        const double innovation = z - static_cast<double>(filter.state()(0));
        const double s = static_cast<double>(filter.covariance()(0, 0)) + measurement_sigma * measurement_sigma;
        nis_sum += innovation * innovation / s;
      }
      REQUIRE(filter.update(Eigen::Matrix<Scalar, 1, 1>(static_cast<Scalar>(z)), h, r) == Status::Ok);
    }
    const Eigen::Vector3d error = truth - filter.state().template cast<double>();
    const Eigen::Matrix3d p = filter.covariance().template cast<double>();
    nees_sum += error.dot(p.ldlt().solve(error));
  }
  // Two-sided 99.9 % bounds by the Wilson–Hilferty approximation of the chi-square quantiles (z = 3.29).
  auto chiSquareBound = [](double dof, double z) {
    const double c = 2.0 / (9.0 * dof);
    return dof * std::pow(1.0 - c + z * std::sqrt(c), 3.0);
  };
  INFO("NEES sum " << nees_sum << " (dof " << 3 * runs << "), NIS sum " << nis_sum << " (dof " << runs << ")");
  CHECK(nees_sum > chiSquareBound(3.0 * runs, -3.29));
  CHECK(nees_sum < chiSquareBound(3.0 * runs, 3.29));
  CHECK(nis_sum > chiSquareBound(runs, -3.29));
  CHECK(nis_sum < chiSquareBound(runs, 3.29));
}

TEMPLATE_TEST_CASE("sequential uncorrelated blocks equal the batch update; the noise factor equals Q", "[kalman]",
                   float, double) {
  using Scalar = TestType;
  constexpr int N = 6;
  std::mt19937 random(8);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  auto randomMatrix = [&](auto shape) {
    using Shape = decltype(shape);
    return Shape::NullaryExpr([&](Eigen::Index, Eigen::Index) { return static_cast<Scalar>(uniform(random)); })
        .eval();
  };
  const auto a = randomMatrix(Eigen::Matrix<Scalar, N, N>());
  const Eigen::Matrix<Scalar, N, N> p0 = a * a.transpose() + Eigen::Matrix<Scalar, N, N>::Identity();
  const auto f = randomMatrix(Eigen::Matrix<Scalar, N, N>());
  const auto g = randomMatrix(Eigen::Matrix<Scalar, N, 2>());  // a rank-2 process noise
  const auto h = randomMatrix(Eigen::Matrix<Scalar, 3, N>());
  const auto z = randomMatrix(Eigen::Matrix<Scalar, 3, 1>());
  const Eigen::Matrix<Scalar, 3, 3> r =
      Eigen::Matrix<Scalar, 3, 1>(Scalar(0.2), Scalar(0.4), Scalar(0.1)).asDiagonal();
  const Eigen::Matrix<Scalar, N, N> q = g * g.transpose();

  KalmanFilter<Scalar, N> batch, sequential;
  REQUIRE(batch.reset(Eigen::Matrix<Scalar, N, 1>::Zero(), p0) == Status::Ok);
  REQUIRE(sequential.reset(Eigen::Matrix<Scalar, N, 1>::Zero(), p0) == Status::Ok);
  DenseKalman truth{RealVector::Zero(N), real(p0)};
  REQUIRE(batch.predict(f, q) == Status::Ok);
  REQUIRE(sequential.predictWithNoiseFactor(f, g) == Status::Ok);
  truth.predict(real(f), real(q));
  REQUIRE(batch.update(z, h, r) == Status::Ok);
  REQUIRE(sequential.update(z.template head<2>().eval(), h.template topRows<2>().eval(),
                            r.template topLeftCorner<2, 2>().eval()) == Status::Ok);
  REQUIRE(sequential.update(z.template tail<1>().eval(), h.template bottomRows<1>().eval(),
                            r.template bottomRightCorner<1, 1>().eval()) == Status::Ok);
  truth.update(real(z), real(h), real(r));
  const double tolerance = std::is_same<Scalar, float>::value ? 2e-5 : 1e-13;
  for (const auto* filter : {&batch, &sequential}) {
    CHECK(normalisedStateError(*filter, truth) < tolerance);
    CHECK(normalisedCovarianceError(*filter, truth.p) < tolerance);
  }
}

TEMPLATE_TEST_CASE("bad measurements are rejected and leave the filter bit-identical", "[kalman]", float, double) {
  using Scalar = TestType;
  using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  KalmanFilter<Scalar, 2> filter;
  REQUIRE(filter.reset(Vector2(Scalar(0.3), Scalar(-0.1)),
                       (Matrix2() << Scalar(2), Scalar(0.5), Scalar(0.5), Scalar(1)).finished()) == Status::Ok);
  const KalmanFilter<Scalar, 2> saved = filter;
  const Eigen::Matrix<Scalar, 1, 2> h(Scalar(1), Scalar(0));
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Scalar inf = std::numeric_limits<Scalar>::infinity();

  CHECK(filter.update(Eigen::Matrix<Scalar, 1, 1>(nan), h, scalarMatrix<Scalar>(0.1)) == Status::SensorRejected);
  CHECK(bitIdentical(filter, saved));
  CHECK(filter.update(Eigen::Matrix<Scalar, 1, 1>(inf), h, scalarMatrix<Scalar>(0.1)) == Status::SensorRejected);
  CHECK(bitIdentical(filter, saved));
  CHECK(filter.update(Eigen::Matrix<Scalar, 1, 1>(-inf), h, scalarMatrix<Scalar>(0.1)) == Status::SensorRejected);
  CHECK(bitIdentical(filter, saved));
  // R < 0: not a covariance.
  CHECK(filter.update(scalarMatrix<Scalar>(1.0), h, scalarMatrix<Scalar>(-5.0)) == Status::SensorRejected);
  CHECK(bitIdentical(filter, saved));
  // H = 0 and R = 0: S = 0 is singular.
  CHECK(filter.update(scalarMatrix<Scalar>(1.0), Eigen::Matrix<Scalar, 1, 2>::Zero(), scalarMatrix<Scalar>(0.0)) ==
        Status::SensorRejected);
  CHECK(bitIdentical(filter, saved));
  CHECK(filter.update(scalarMatrix<Scalar>(1.0), Eigen::Matrix<Scalar, 1, 2>(nan, Scalar(0)),
                      scalarMatrix<Scalar>(0.1)) == Status::InvalidInput);
  CHECK(bitIdentical(filter, saved));
  CHECK(filter.predict((Matrix2() << Scalar(1), inf, Scalar(0), Scalar(1)).finished(), Matrix2::Zero()) ==
        Status::InvalidInput);
  CHECK(bitIdentical(filter, saved));
  CHECK(filter.predictWithNoiseFactor(Matrix2::Identity(), Matrix2::Constant(nan)) == Status::InvalidInput);
  CHECK(bitIdentical(filter, saved));
  // A negative-definite Q is not a covariance.
  CHECK(filter.predict(Matrix2::Identity(), Matrix2(Scalar(-10) * Matrix2::Identity())) ==
        Status::NotPositiveSemiDefinite);
  CHECK(bitIdentical(filter, saved));
  // A singular F with Q = 0 makes the predicted P singular.
  CHECK(filter.predict(Matrix2::Zero(), Matrix2::Zero()) == Status::NotPositiveDefinite);
  CHECK(bitIdentical(filter, saved));
  CHECK(filter.reset(Vector2::Zero(), Matrix2(-Matrix2::Identity())) == Status::InvalidInput);
  CHECK(bitIdentical(filter, saved));
  CHECK(filter.reset(Vector2(nan, Scalar(0)), Matrix2::Identity()) == Status::InvalidInput);
  CHECK(bitIdentical(filter, saved));
  // A good measurement afterwards still works.
  CHECK(filter.update(scalarMatrix<Scalar>(1.0), h, scalarMatrix<Scalar>(0.1)) == Status::Ok);
  // A Q with a rounding-size negative diagonal (a tenth of the 32 ε² max Q_kk a 2×2 factorisation may lose) is
  // a PSD Q to rounding; ten times that tolerance is not.
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  const Scalar rounding = Scalar(32) * eps * eps;
  const Matrix2 q_rounding = Vector2(Scalar(1), Scalar(-0.1) * rounding).asDiagonal();
  const Matrix2 q_negative = Vector2(Scalar(1), Scalar(-10) * rounding).asDiagonal();
  CHECK(filter.predict(Matrix2::Identity(), q_rounding) == Status::Ok);
  CHECK(filter.predict(Matrix2::Identity(), q_negative) == Status::NotPositiveSemiDefinite);
}

TEMPLATE_TEST_CASE("prediction with a known input adds B u", "[kalman]", float, double) {
  using Scalar = TestType;
  using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  KalmanFilter<Scalar, 2> filter;
  REQUIRE(filter.reset(Vector2(Scalar(1), Scalar(2)), Matrix2::Identity()) == Status::Ok);
  const Matrix2 f = (Matrix2() << Scalar(1), Scalar(0.1), Scalar(0), Scalar(1)).finished();
  const Vector2 b(Scalar(0.005), Scalar(0.1));
  REQUIRE(filter.predict(f, Matrix2::Zero(), b, Eigen::Matrix<Scalar, 1, 1>(Scalar(3))) == Status::Ok);
  // x = F x₀ + B u, P = F Fᵀ by hand.
  CHECK(filter.state()(0) == Approx(1.0 + 0.2 + 0.015).epsilon(1e-6));
  CHECK(filter.state()(1) == Approx(2.0 + 0.3).epsilon(1e-6));
  CHECK(filter.covariance()(0, 0) == Approx(1.01).epsilon(1e-6));
  CHECK(filter.covariance()(0, 1) == Approx(0.1).epsilon(1e-6));
  CHECK(filter.covariance()(1, 1) == Approx(1.0).epsilon(1e-6));
}

TEMPLATE_TEST_CASE("the delay buffer returns the command pushed d cycles ago", "[kalman][delay]", float, double) {
  using Scalar = TestType;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  CommandDelayBuffer<Scalar, 4> buffer(2, 3);
  CHECK_FALSE(buffer.initialized());
  VectorX command(2);
  for (int k = 0; k < 12; ++k) {
    command << static_cast<Scalar>(k), static_cast<Scalar>(-2 * k);
    REQUIRE(buffer.push(command) == Status::Ok);
    const int expected = std::max(0, k - 3);  // before 3 pushes the first command stands in
    CHECK(buffer.delayed()(0) == static_cast<Scalar>(expected));
    CHECK(buffer.delayed()(1) == static_cast<Scalar>(-2 * expected));
    CHECK(buffer.ago(4)(0) == static_cast<Scalar>(std::max(0, k - 4)));
  }
  CHECK(buffer.setDelay(4) == Status::Ok);
  CHECK(buffer.delayed()(0) == Scalar(7));
  CHECK(buffer.setDelay(5) == Status::InvalidInput);
  CHECK(buffer.setDelay(-1) == Status::InvalidInput);
  CHECK(buffer.delay() == 4);
  VectorX bad(2);
  bad << std::numeric_limits<Scalar>::quiet_NaN(), Scalar(0);
  CHECK(buffer.push(bad) == Status::InvalidInput);
  CHECK(buffer.ago(0)(0) == Scalar(11));
  CHECK(buffer.push(VectorX::Zero(3)) == Status::DimensionMismatch);
  CHECK(buffer.ago(0)(0) == Scalar(11));
  CHECK_THROWS_AS((CommandDelayBuffer<Scalar, 4>(2, 5)), std::invalid_argument);
  CHECK_THROWS_AS((CommandDelayBuffer<Scalar, 4>(0, 1)), std::invalid_argument);
}
