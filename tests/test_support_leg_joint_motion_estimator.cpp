// DifferenceFilter against the square-root KalmanFilter (a second algorithm: Householder triangularisations of the
// covariance factor) on the same model and measurements; SupportLegJointMotionEstimator against the full
// JointMotionEstimator on a moving NAO with the gyro (the same filter equations, other numerics: block vs scalar
// updates, dense double covariance vs square-root factor); rejected sensor values.
#include <catch2/catch.hpp>

#include "kickdyn/estimation/difference_filter.hpp"
#include "kickdyn/estimation/joint_motion_estimator.hpp"
#include "kickdyn/estimation/kalman_filter.hpp"
#include "kickdyn/estimation/support_leg_joint_motion_estimator.hpp"
#include "kickdyn/robots/nao.hpp"
#include "kickdyn/robots/nao_joint_motion_estimation.hpp"

#include <cmath>
#include <limits>
#include <random>

using namespace kickdyn;

TEMPLATE_TEST_CASE("difference filter equals the square-root Kalman filter", "[estimation]", float, double) {
  using Scalar = TestType;
  constexpr int kJoints = 6;
  constexpr int kStates = 3 * kJoints;
  // The parameters as the Scalar filter sees them (float rounding included), so both filters solve one problem.
  const double t = static_cast<double>(Scalar(0.01));
  const Eigen::Vector3d process = Eigen::Vector3d(1e-3, 2e-3, 5e-2).cast<Scalar>().template cast<double>();
  const Eigen::Vector3d initial = Eigen::Vector3d(1e-2, 1e-1, 1.0).cast<Scalar>().template cast<double>();
  DifferenceFilter<Scalar, kJoints> structured;
  structured.configure(Scalar(t), process.cast<Scalar>(), initial.cast<Scalar>());
  // The same model for the square-root filter, in double, built densely.
  Eigen::Matrix3d block;
  block << 1, t, t * t / 2, 0, 1, t, 0, 0, 1;
  Eigen::Matrix<double, kStates, kStates> f = Eigen::Matrix<double, kStates, kStates>::Zero();
  Eigen::Matrix<double, kStates, kStates> g = Eigen::Matrix<double, kStates, kStates>::Zero();
  Eigen::Matrix<double, kStates, kStates> p0 = Eigen::Matrix<double, kStates, kStates>::Zero();
  for (int j = 0; j < kJoints; ++j) {
    f.block<3, 3>(3 * j, 3 * j) = block;
    g.block<3, 3>(3 * j, 3 * j) = process.asDiagonal();
    p0.block<3, 3>(3 * j, 3 * j) = initial.cwiseAbs2().asDiagonal();
  }
  KalmanFilter<double, kStates> reference;
  REQUIRE(reference.reset(Eigen::Matrix<double, kStates, 1>::Zero(), p0) == Status::Ok);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double r_angle = 1e-4;
  const double r_gyro = 4e-4;
  for (int k = 0; k < 300; ++k) {
    structured.predict();
    REQUIRE(reference.predictWithNoiseFactor(f, g) == Status::Ok);
    for (int j = 0; j < kJoints; ++j) {
      const double z = 0.01 * std::sin(0.05 * k + j) + 0.01 * normal(rng);
      const auto zs = static_cast<Scalar>(z);  // the structured filter sees the Scalar value
      REQUIRE(structured.updateAngle(j, zs, Scalar(r_angle)) == Status::Ok);
      Eigen::Matrix<double, 1, kStates> h = Eigen::Matrix<double, 1, kStates>::Zero();
      h(3 * j) = 1.0;
      REQUIRE(reference.update(Eigen::Matrix<double, 1, 1>(static_cast<double>(zs)), h,
                               Eigen::Matrix<double, 1, 1>(static_cast<double>(Scalar(r_angle)))) == Status::Ok);
    }
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Matrix<double, 1, kStates> h;
      for (int i = 0; i < kStates; ++i) h(i) = std::cos(0.3 * i + axis + 0.01 * k);
      const double z = 0.02 * normal(rng);
      const auto zs = static_cast<Scalar>(z);
      REQUIRE(structured.update(h, zs, Scalar(r_gyro)) == Status::Ok);
      REQUIRE(reference.update(Eigen::Matrix<double, 1, 1>(static_cast<double>(zs)), h,
                               Eigen::Matrix<double, 1, 1>(static_cast<double>(Scalar(r_gyro)))) == Status::Ok);
    }
  }
  const Eigen::Matrix<double, kStates, kStates> p = reference.covariance();
  CHECK((structured.state() - reference.state()).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((structured.covariance() - p).cwiseAbs().maxCoeff() < 1e-9 * p.cwiseAbs().maxCoeff());
  CHECK((structured.covariance() - structured.covariance().transpose()).cwiseAbs().maxCoeff() <
        1e-14 * p.cwiseAbs().maxCoeff());
}

namespace {

/// One predict() of `filter` against the definition F P Fᵀ + Q with F, Q built densely.
template <typename Filter>
void checkPredictAgainstDenseModel(Filter& filter, double t, const Eigen::Vector3d& process) {
  constexpr int kStates = Filter::kStates;
  Eigen::Matrix3d block;
  block << 1, t, t * t / 2, 0, 1, t, 0, 0, 1;
  Eigen::Matrix<double, kStates, kStates> f = Eigen::Matrix<double, kStates, kStates>::Zero();
  Eigen::Matrix<double, kStates, kStates> q = Eigen::Matrix<double, kStates, kStates>::Zero();
  for (int j = 0; j < kStates / 3; ++j) {
    f.template block<3, 3>(3 * j, 3 * j) = block;
    q.template block<3, 3>(3 * j, 3 * j) = process.cwiseAbs2().asDiagonal();
  }
  const Eigen::Matrix<double, kStates, kStates> expected = f * filter.covariance() * f.transpose() + q;
  const Eigen::Matrix<double, kStates, 1> expected_state = f * filter.state();
  filter.predict();
  CHECK((filter.covariance() - expected).cwiseAbs().maxCoeff() < 1e-14 * expected.cwiseAbs().maxCoeff());
  CHECK((filter.state() - expected_state).cwiseAbs().maxCoeff() < 1e-14 * (1.0 + expected_state.norm()));
  CHECK(filter.covariance() == filter.covariance().transpose());
}

}  // namespace

TEMPLATE_TEST_CASE("difference filter: prediction is F P Fᵀ + Q, updates keep P symmetric positive definite",
                   "[estimation]", float, double) {
  using Scalar = TestType;
  const double t = static_cast<double>(Scalar(0.012));
  const Eigen::Vector3d process = Eigen::Vector3d(1e-4, 3e-3, 0.2).cast<Scalar>().template cast<double>();
  const Eigen::Vector3d initial = Eigen::Vector3d(1e-3, 1e-2, 0.5).cast<Scalar>().template cast<double>();
  DifferenceFilter<Scalar, 6> leg;
  DifferenceFilter<Scalar, 1> joint;
  leg.configure(Scalar(t), process.cast<Scalar>(), initial.cast<Scalar>());
  joint.configure(Scalar(t), process.cast<Scalar>(), initial.cast<Scalar>());
  std::mt19937 rng(17);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < 400; ++k) {
    checkPredictAgainstDenseModel(leg, t, process);
    checkPredictAgainstDenseModel(joint, t, process);
    // Angles with a very precise sensor (r down to 1e-14: s ≈ P_ii, the ill-conditioned case of P − u uᵀ / s)
    // and dense gyro rows, one after another.
    const Scalar r_angle = Scalar(k % 3 == 0 ? 1e-14 : 1e-6);
    for (int j = 0; j < 6; ++j) {
      REQUIRE(leg.updateAngle(j, static_cast<Scalar>(1e-3 * normal(rng)), r_angle) == Status::Ok);
    }
    REQUIRE(joint.updateAngle(0, static_cast<Scalar>(1e-3 * normal(rng)), r_angle) == Status::Ok);
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Matrix<double, 1, 18> h;
      for (int i = 0; i < 18; ++i) h(i) = std::cos(0.7 * i + axis + 0.03 * k);
      REQUIRE(leg.update(h, static_cast<Scalar>(1e-2 * normal(rng)), Scalar(2.5e-5)) == Status::Ok);
    }
    REQUIRE(leg.covariance() == leg.covariance().transpose());
    REQUIRE(joint.covariance() == joint.covariance().transpose());
    REQUIRE(leg.covariance().llt().info() == Eigen::Success);
    REQUIRE(joint.covariance().llt().info() == Eigen::Success);
  }
}

TEST_CASE("difference filter refuses bad measurements and keeps its state", "[estimation]") {
  DifferenceFilter<double, 2> filter;
  filter.predict();
  const auto x = filter.state();
  const auto p = filter.covariance();
  CHECK(filter.updateAngle(1, std::numeric_limits<double>::quiet_NaN(), 1e-4) == Status::SensorRejected);
  CHECK(filter.updateAngle(0, 0.1, -1.0) == Status::SensorRejected);  // s = P₀₀ − 1 < 0
  CHECK(filter.state() == x);
  CHECK(filter.covariance() == p);
}

namespace {

/// A NAO in motion: every joint on a slow sinusoid around the middle of its range.
Eigen::VectorXd commandAt(const JointMotionEstimatorConfig& config, int k) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(config.lower_limits.size()));
  for (Eigen::Index c = 0; c < q.size(); ++c) {
    const double lower = config.lower_limits[static_cast<std::size_t>(c)];
    const double upper = config.upper_limits[static_cast<std::size_t>(c)];
    const double ramp = std::min(1.0, k / 100.0);  // from rest
    q(c) = 0.5 * (lower + upper) + ramp * 0.1 * (upper - lower) * std::sin(0.02 * k + 0.7 * static_cast<double>(c));
  }
  return q;
}

}  // namespace

TEST_CASE("support-leg estimator equals the full joint-motion estimator", "[estimation]") {
  const Model<double> model(nao::description(nao::Version::V5), "l_sole");
  JointMotionEstimatorConfig config = nao::jointMotionEstimatorConfig(nao::Version::V5, model);
  config.gyro_stddev = 0.005;  // the engine's numbers (engine_config.hpp)
  config.initial_position_stddev = 0.05 * nao::detail::kRadPerDegree;
  config.initial_velocity_stddev = 0.5 * nao::detail::kRadPerDegree;
  config.initial_acceleration_stddev = 5.0 * nao::detail::kRadPerDegree;
  for (const int support_leg : {0, 1}) {
    CAPTURE(support_leg);
    config.support_leg = support_leg;
    JointMotionEstimator<double> full(model, config);
    SupportLegJointMotionEstimator<double> structured(model, config);
    REQUIRE(full.reset(commandAt(config, 0)) == Status::Ok);
    REQUIRE(structured.reset(commandAt(config, 0)) == Status::Ok);
    // The gyro of the true motion (the delayed command) through the support leg's own gyro model, plus noise.
    SupportLegGyroModel<double, 6> gyro_model(model, config.legs[static_cast<std::size_t>(support_leg)].sole_link,
                                              config.imu_link,
                                              config.legs[static_cast<std::size_t>(support_leg)].joint_names);
    Workspace<double> workspace(model);
    std::mt19937 rng(9);
    std::normal_distribution<double> angle_noise(0.0, std::sqrt(config.measurement_variance));
    std::normal_distribution<double> gyro_noise(0.0, config.gyro_stddev);
    const int delay = config.command_delay_cycles;
    double worst_angle = 0, worst_rate = 0, worst_acceleration = 0;
    for (int k = 1; k < 400; ++k) {
      const Eigen::VectorXd command = commandAt(config, k);
      const Eigen::VectorXd truth = commandAt(config, k - delay);
      const Eigen::VectorXd truth_rate = (commandAt(config, k - delay + 1) - commandAt(config, k - delay - 1)) /
                                         (2 * config.cycle_time);
      Eigen::VectorXd measured = truth;
      for (Eigen::Index c = 0; c < measured.size(); ++c) measured(c) += angle_noise(rng);
      Eigen::Matrix<double, 3, 6> imu_J_leg;
      REQUIRE(gyro_model.compute(model, workspace, truth, imu_J_leg) == Status::Ok);
      Eigen::Matrix<double, 6, 1> leg_rates;
      for (int i = 0; i < 6; ++i) leg_rates(i) = truth_rate(gyro_model.coordinate(i));
      Eigen::Vector3d gyro = imu_J_leg * leg_rates;
      for (int a = 0; a < 3; ++a) gyro(a) += gyro_noise(rng);
      REQUIRE(full.update(command, measured, gyro) == Status::Ok);
      REQUIRE(structured.update(command, measured, gyro) == Status::Ok);
      worst_angle = std::max(worst_angle, (full.position() - structured.position()).cwiseAbs().maxCoeff());
      worst_rate = std::max(worst_rate, (full.velocity() - structured.velocity()).cwiseAbs().maxCoeff());
      worst_acceleration =
          std::max(worst_acceleration, (full.acceleration() - structured.acceleration()).cwiseAbs().maxCoeff());
    }
    CHECK(worst_angle < 1e-9);
    CHECK(worst_rate < 1e-7);
    CHECK(worst_acceleration < 1e-5);
  }
}

TEMPLATE_TEST_CASE("support-leg estimator rejects bad sensor values with a status", "[estimation]", float, double) {
  using Scalar = TestType;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const Model<Scalar> model(nao::description(nao::Version::V5), "l_sole");
  const JointMotionEstimatorConfig config = nao::jointMotionEstimatorConfig(nao::Version::V5, model);
  SupportLegJointMotionEstimator<Scalar> estimator(model, config);
  const VectorX q = commandAt(config, 0).cast<Scalar>();
  const Eigen::Matrix<Scalar, 3, 1> gyro = Eigen::Matrix<Scalar, 3, 1>::Zero();
  REQUIRE(estimator.reset(q) == Status::Ok);
  REQUIRE(estimator.update(q, q, gyro) == Status::Ok);
  VectorX bad = q;
  bad(1) = std::numeric_limits<Scalar>::quiet_NaN();
  bad(4) = Scalar(50);
  CHECK(estimator.update(q, bad, gyro) == Status::SensorRejected);
  CHECK(estimator.rejectedJointCount() == 2);
  CHECK(estimator.gyroUsed());
  const Eigen::Matrix<Scalar, 3, 1> bad_gyro(Scalar(0), std::numeric_limits<Scalar>::infinity(), Scalar(0));
  CHECK(estimator.update(q, q, bad_gyro) == Status::SensorRejected);
  CHECK_FALSE(estimator.gyroUsed());
  CHECK(estimator.position().allFinite());
  CHECK(estimator.velocity().allFinite());
  CHECK(estimator.acceleration().allFinite());
  CHECK((estimator.position() - q).cwiseAbs().maxCoeff() < Scalar(1e-3));
  VectorX bad_command = q;
  bad_command(0) = std::numeric_limits<Scalar>::infinity();
  CHECK(estimator.update(bad_command, q, gyro) == Status::InvalidInput);
  CHECK(estimator.update(VectorX::Zero(3), q, gyro) == Status::DimensionMismatch);
  JointMotionEstimatorConfig wrong = config;
  wrong.gyro_axes = 4;
  CHECK_THROWS_AS(SupportLegJointMotionEstimator<Scalar>(model, wrong), std::invalid_argument);
}
