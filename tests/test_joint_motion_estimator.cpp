// Tests of the joint-motion estimator on the NAO model: the gyro measurement model against finite differences of
// the torso orientation, convergence on a synthetic delayed plant, 2- vs 3-axis gyro, rejection of bad sensors.
#include <catch2/catch.hpp>

#include "kickdyn/estimation/joint_motion_estimator.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/robots/nao.hpp"
#include "kickdyn/robots/nao_joint_motion_estimation.hpp"
#include "support/approx.hpp"

#include <cmath>
#include <random>

using namespace kickdyn;
using kickdyn::test::IsApprox;

namespace {

template <typename Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

// A pose inside every joint's range: the middle of the limits.
template <typename Scalar>
VectorX<Scalar> middlePose(const JointMotionEstimatorConfig& config) {
  VectorX<Scalar> q(static_cast<Eigen::Index>(config.lower_limits.size()));
  for (Eigen::Index c = 0; c < q.size(); ++c) {
    q(c) = static_cast<Scalar>(0.5 * (config.lower_limits[static_cast<std::size_t>(c)] +
                                      config.upper_limits[static_cast<std::size_t>(c)]));
  }
  return q;
}

// Smooth true joint motion: θ(t) = θ_mid + a sin(w t + φ), per coordinate.
struct Motion {
  Eigen::VectorXd mid, amplitude, omega, phase;
  double angle(Eigen::Index c, double t) const { return mid(c) + amplitude(c) * std::sin(omega(c) * t + phase(c)); }
  double rate(Eigen::Index c, double t) const {
    return amplitude(c) * omega(c) * std::cos(omega(c) * t + phase(c));
  }
  double acceleration(Eigen::Index c, double t) const {
    return -amplitude(c) * omega(c) * omega(c) * std::sin(omega(c) * t + phase(c));
  }
};

Motion makeMotion(const JointMotionEstimatorConfig& config, unsigned seed) {
  const auto n = static_cast<Eigen::Index>(config.lower_limits.size());
  Motion motion{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (Eigen::Index c = 0; c < n; ++c) {
    const double lower = config.lower_limits[static_cast<std::size_t>(c)];
    const double upper = config.upper_limits[static_cast<std::size_t>(c)];
    motion.mid(c) = 0.5 * (lower + upper);
    motion.amplitude(c) = 0.2 * (upper - lower) * (0.5 + 0.5 * unit(random));
    motion.omega(c) = 2.0 + 4.0 * unit(random);
    motion.phase(c) = 6.28 * unit(random);
  }
  return motion;
}

}  // namespace

TEMPLATE_TEST_CASE("the support-leg gyro model equals finite differences of the torso orientation", "[estimation]",
                   float, double) {
  using Scalar = TestType;
  for (const char* root : {"l_sole", "torso", "r_sole"}) {
    const Model<double> model(nao::description(nao::Version::V5), root);
    const Model<Scalar> model_s(nao::description(nao::Version::V5), root);
    Workspace<double> workspace(model);
    Workspace<Scalar> workspace_s(model_s);
    const JointMotionEstimatorConfig config = nao::jointMotionEstimatorConfig(nao::Version::V5, model);
    std::mt19937 random(42);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    for (int leg = 0; leg < 2; ++leg) {
      const auto& leg_config = config.legs[static_cast<std::size_t>(leg)];
      const SupportLegGyroModel<Scalar, 6> gyro_model(model_s, leg_config.sole_link, config.imu_link,
                                                      leg_config.joint_names);
      const Eigen::Index sole = model.requireLink(leg_config.sole_link);
      const Eigen::Index torso = model.requireLink(config.imu_link);
      for (int trial = 0; trial < 5; ++trial) {
        Eigen::VectorXd q = middlePose<double>(config);
        Eigen::VectorXd qd = Eigen::VectorXd::Zero(q.size());
        for (Eigen::Index c = 0; c < q.size(); ++c) {
          q(c) += 0.3 * uniform(random);
          qd(c) = uniform(random);  // every joint moves; only the leg's may show in the gyro
        }
        // ω in the torso frame from R(t)ᵀ Ṙ(t), R = sole_R_torso, by a central difference of the rotation.
        auto soleRTorso = [&](const Eigen::VectorXd& angles) {
          REQUIRE(computeForwardKinematics(model, workspace, angles) == Status::Ok);
          return (linkPose(model, workspace, sole).rotation.transpose() * linkPose(model, workspace, torso).rotation)
              .eval();
        };
        const double h = 1e-6;
        const Eigen::Matrix3d minus = soleRTorso(q - h * qd);
        const Eigen::Matrix3d plus = soleRTorso(q + h * qd);
        const Eigen::AngleAxisd step(minus.transpose() * plus);
        const Eigen::Vector3d omega_fd = step.axis() * step.angle() / (2.0 * h);

        Eigen::Matrix<Scalar, 3, 6> imu_J_leg;
        REQUIRE(gyro_model.compute(model_s, workspace_s, q.cast<Scalar>(), imu_J_leg) == Status::Ok);
        Eigen::Matrix<double, 6, 1> leg_rates;
        for (int i = 0; i < 6; ++i) {
          leg_rates(i) = qd(gyro_model.coordinate(i));
        }
        const double tolerance = std::is_same<Scalar, float>::value ? 2e-5 : 1e-7;
        CHECK_THAT((imu_J_leg.template cast<double>() * leg_rates).eval(), IsApprox(omega_fd, tolerance, tolerance));
      }
    }
  }
}

TEST_CASE("the gyro model refuses joint lists that are not the leg's path", "[estimation]") {
  const Model<double> model(nao::description(nao::Version::V5), "l_sole");
  std::vector<std::string> names = {"LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll"};
  CHECK_NOTHROW(SupportLegGyroModel<double, 6>(model, "l_sole", "torso", names));
  names[5] = "HeadYaw";
  CHECK_THROWS_AS((SupportLegGyroModel<double, 6>(model, "l_sole", "torso", names)), std::invalid_argument);
  names.pop_back();
  CHECK_THROWS_AS((SupportLegGyroModel<double, 6>(model, "l_sole", "torso", names)), std::invalid_argument);
  names.push_back("LNoSuchJoint");
  CHECK_THROWS_AS((SupportLegGyroModel<double, 6>(model, "l_sole", "torso", names)), std::invalid_argument);
}

namespace {

// Runs the estimator against a plant whose joints follow the commands `delay` cycles late plus a constant offset,
// measured with seeded noise; the gyro reports the true torso rate of the support leg (2 or 3 axes).
template <typename Scalar>
void runSyntheticPlant(int gyro_axes, JointMotionEstimatorConfig config, double angle_tolerance,
                       double rate_tolerance, double acceleration_tolerance) {
  const Model<Scalar> model(nao::description(nao::Version::V5), "l_sole");
  Workspace<Scalar> plant_workspace(model);
  config.gyro_axes = gyro_axes;
  JointMotionEstimator<Scalar> estimator(model, config);
  const Motion motion = makeMotion(config, 9);
  const Eigen::Index n = model.numCoordinates();
  const double t_cycle = config.cycle_time;
  const int delay = config.command_delay_cycles;
  Eigen::VectorXd offset(n);
  std::mt19937 random(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (Eigen::Index c = 0; c < n; ++c) {
    offset(c) = 0.01 * uniform(random);
  }
  std::normal_distribution<double> angle_noise(0.0, std::sqrt(config.measurement_variance));
  std::normal_distribution<double> gyro_noise(0.0, config.gyro_stddev);
  const SupportLegGyroModel<Scalar, 6>& gyro_model = estimator.gyroModel(0);
  VectorX<Scalar> command(n), measured(n), true_q(n), true_qd(n), true_qdd(n);
  double worst_angle = 0.0, worst_rate = 0.0, worst_acceleration = 0.0;
  for (int k = 0; k < 600; ++k) {
    const double now = k * t_cycle;
    const double reached = (k - delay) * t_cycle;  // the command that reaches the joints now
    for (Eigen::Index c = 0; c < n; ++c) {
      command(c) = static_cast<Scalar>(motion.angle(c, now) - offset(c));
      true_q(c) = static_cast<Scalar>(motion.angle(c, reached));
      true_qd(c) = static_cast<Scalar>(motion.rate(c, reached));
      true_qdd(c) = static_cast<Scalar>(motion.acceleration(c, reached));
      measured(c) = static_cast<Scalar>(motion.angle(c, reached) + angle_noise(random));
    }
    // The plant's first commands are the same constant: before they reach the joints the robot stands still.
    if (k < delay) {
      for (Eigen::Index c = 0; c < n; ++c) {
        true_q(c) = static_cast<Scalar>(motion.angle(c, 0.0));
        measured(c) = true_q(c);
      }
    }
    Eigen::Matrix<Scalar, 3, 6> imu_J_leg;
    REQUIRE(gyro_model.compute(model, plant_workspace, true_q, imu_J_leg) == Status::Ok);
    Eigen::Matrix<Scalar, 6, 1> leg_rates;
    for (int i = 0; i < 6; ++i) {
      leg_rates(i) = true_qd(gyro_model.coordinate(i));
    }
    Eigen::Matrix<Scalar, 3, 1> gyro = imu_J_leg * leg_rates;
    for (int a = 0; a < 3; ++a) {
      gyro(a) += static_cast<Scalar>(gyro_noise(random));
    }
    if (gyro_axes == 2) {
      gyro(2) = std::numeric_limits<Scalar>::quiet_NaN();  // a V4 has no z axis
    }
    const Status status = estimator.update(command, measured, gyro);
    REQUIRE(status == Status::Ok);
    REQUIRE(allFinite(estimator.position()));
    if (k >= 400) {
      worst_angle = std::max(worst_angle, static_cast<double>((estimator.position() - true_q).cwiseAbs().maxCoeff()));
      worst_rate = std::max(worst_rate, static_cast<double>((estimator.velocity() - true_qd).cwiseAbs().maxCoeff()));
      worst_acceleration = std::max(
          worst_acceleration, static_cast<double>((estimator.acceleration() - true_qdd).cwiseAbs().maxCoeff()));
    }
  }
  INFO("worst errors over cycles 400..599: angle " << worst_angle << " rad, rate " << worst_rate
                                                   << " rad/s, acceleration " << worst_acceleration << " rad/s²");
  CHECK(worst_angle < angle_tolerance);
  CHECK(worst_rate < rate_tolerance);
  CHECK(worst_acceleration < acceleration_tolerance);
}

}  // namespace

TEMPLATE_TEST_CASE("estimates converge to the true motion of a delayed, offset plant", "[estimation]", float,
                   double) {
  const Model<double> model(nao::description(nao::Version::V5), "l_sole");
  JointMotionEstimatorConfig config = nao::jointMotionEstimatorConfig(nao::Version::V5, model);
  // With Wenk's process noise the offset is learnt within the first cycles (large initial variance); the
  // commanded motion's central differences carry the rates: errors are the O(T²) difference error and noise.
  SECTION("3-axis gyro (V5/V6)") { runSyntheticPlant<TestType>(3, config, 2e-3, 2e-2, 0.3); }
  SECTION("2-axis gyro (V4)") { runSyntheticPlant<TestType>(2, config, 2e-3, 2e-2, 0.3); }
}

TEMPLATE_TEST_CASE("bad sensor values are rejected, the estimate holds and stays finite", "[estimation]", float,
                   double) {
  using Scalar = TestType;
  const Model<Scalar> model(nao::description(nao::Version::V6), "r_sole");
  JointMotionEstimatorConfig config = nao::jointMotionEstimatorConfig(nao::Version::V6, model);
  config.support_leg = 1;
  JointMotionEstimator<Scalar> estimator(model, config);
  const VectorX<Scalar> q = middlePose<Scalar>(config);
  const Eigen::Matrix<Scalar, 3, 1> still = Eigen::Matrix<Scalar, 3, 1>::Zero();
  for (int k = 0; k < 50; ++k) {
    REQUIRE(estimator.update(q, q, still) == Status::Ok);
  }
  const VectorX<Scalar> held = estimator.position();
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  VectorX<Scalar> bad = q;
  bad(3) = nan;
  bad(5) = std::numeric_limits<Scalar>::infinity();
  bad(7) = static_cast<Scalar>(config.upper_limits[7] + 0.5);
  CHECK(estimator.update(q, bad, still) == Status::SensorRejected);
  CHECK(estimator.rejectedJointCount() == 3);
  CHECK(estimator.gyroUsed());
  CHECK(allFinite(estimator.position()));
  CHECK(allFinite(estimator.velocity()));
  CHECK(allFinite(estimator.acceleration()));
  CHECK_THAT(estimator.position(), IsApprox(held, Scalar(1e-4)));

  const Eigen::Matrix<Scalar, 3, 1> bad_gyro(nan, Scalar(0), Scalar(0));
  CHECK(estimator.update(q, q, bad_gyro) == Status::SensorRejected);
  CHECK_FALSE(estimator.gyroUsed());
  CHECK(estimator.rejectedJointCount() == 0);
  CHECK(estimator.update(q, q, Eigen::Matrix<Scalar, 3, 1>(Scalar(20), Scalar(0), Scalar(0))) ==
        Status::SensorRejected);
  CHECK_FALSE(estimator.gyroUsed());

  // A bad command is refused outright and changes nothing.
  const VectorX<Scalar> before = estimator.position();
  VectorX<Scalar> bad_command = q;
  bad_command(0) = nan;
  CHECK(estimator.update(bad_command, q, still) == Status::InvalidInput);
  CHECK(estimator.position() == before);
  CHECK(estimator.update(VectorX<Scalar>::Zero(3), q, still) == Status::DimensionMismatch);
  CHECK(estimator.position() == before);

  // Everything NaN for many cycles: pure prediction, still finite, and good data brings it back.
  const VectorX<Scalar> all_nan = VectorX<Scalar>::Constant(q.size(), nan);
  for (int k = 0; k < 100; ++k) {
    CHECK(estimator.update(q, all_nan, Eigen::Matrix<Scalar, 3, 1>::Constant(nan)) == Status::SensorRejected);
  }
  CHECK(allFinite(estimator.position()));
  CHECK(allFinite(estimator.velocity()));
  CHECK(estimator.update(q, q, still) == Status::Ok);
  CHECK_THAT(estimator.position(), IsApprox(q, Scalar(1e-3)));
}

TEST_CASE("estimator configuration is validated", "[estimation]") {
  const Model<double> model(nao::description(nao::Version::V5), "l_sole");
  const JointMotionEstimatorConfig good = nao::jointMotionEstimatorConfig(nao::Version::V5, model);
  CHECK_NOTHROW(JointMotionEstimator<double>(model, good));
  auto refused = [&](auto change) {
    JointMotionEstimatorConfig config = good;
    change(config);
    CHECK_THROWS_AS((JointMotionEstimator<double>(model, config)), std::invalid_argument);
  };
  refused([](auto& c) { c.cycle_time = 0.0; });
  refused([](auto& c) { c.command_delay_cycles = 11; });
  refused([](auto& c) { c.command_delay_cycles = -1; });
  refused([](auto& c) { c.gyro_axes = 1; });
  refused([](auto& c) { c.measurement_variance = -1.0; });
  refused([](auto& c) { c.position_stddev = std::nan(""); });
  refused([](auto& c) { c.limit_margin = -0.1; });
  refused([](auto& c) { c.lower_limits.pop_back(); });
  refused([](auto& c) { c.upper_limits[0] = c.lower_limits[0] - 1.0; });
  refused([](auto& c) { c.imu_link = "no_such_link"; });
  refused([](auto& c) { c.legs[1].joint_names[0] = "HeadYaw"; });
  refused([](auto& c) { c.support_leg = 2; });
}
