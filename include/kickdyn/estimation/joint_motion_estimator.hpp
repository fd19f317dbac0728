/// @file joint_motion_estimator.hpp
/// Joint angle, rate and acceleration estimates from commands, joint-angle sensors and the torso gyro (Wenk &
/// Röfer 2014, Sect. 3.1, after Belanger 1992).
///
/// The measured angles are too noisy to differentiate, so the commanded motion (θ_c, θ̇_c, θ̈_c) is differentiated
/// instead: the commands pass a delay buffer of `command_delay_cycles` so that θ_c is the command that reaches the
/// joint now, and θ̇_c, θ̈_c are central differences around it (the buffer holds the commands after it too:
/// five-point stencils for a delay ≥ 2, three points for 1, backward differences for 0). Kalman filters estimate
/// only the difference between actual and commanded motion, d = (Δθ, Δθ̇, Δθ̈), modelled per joint as constant
/// acceleration driven by small white noise:
///   d ← F d + w,  F = [1 T T²/2; 0 1 T; 0 0 1],  Q = diag(σ_pos², σ_vel², σ_acc²)  (per cycle),
/// measured by z = θ_measured − θ_c = [1 0 0] d + v, v ~ N(0, r). Every joint outside the two legs has its own
/// 3-state filter; each leg has one combined 3L-state filter (joint i at rows 3i..3i+2) so that the gyro of the IMU
/// link can correct the rates of the current support leg:
///   ω_gyro − J θ̇_c,leg + D Δθ̂_leg = D Δθ_leg + J Δθ̇_leg + v_gyro,  J = imu_J_leg(θ̂),  D = ∂ω/∂θ_leg at θ̂̇
/// (an extended-filter update linearised at the estimate, see support_leg_gyro_model.hpp), using the gyro's first
/// two axes (NAO V4) or all three (V5/V6). The estimate is θ = θ_c + Δθ, θ̇ = θ̇_c + Δθ̇,
/// θ̈ = θ̈_c + Δθ̈. A coordinate that belongs to both legs (the NAO's single HipYawPitch motor) is reported from the
/// support leg's filter.
///
/// Units: rad, rad/s, rad/s², s; q in the Model's coordinate order; gyro in the IMU link's frame. Bad sensor values
/// (NaN/Inf, joint angles outside the limits by more than the margin, gyro outside its range) are not used: the
/// affected filters only predict, update() says SensorRejected and every estimate stays finite. Configuration is
/// validated in the constructor (std::invalid_argument); update() is noexcept and allocates nothing.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/estimation/delayed_command_estimate.hpp"
#include "kickdyn/estimation/kalman_filter.hpp"
#include "kickdyn/estimation/support_leg_gyro_model.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/status.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace kickdyn {

/// One leg: its sole link and the revolute joints between the sole and the IMU link (by name).
struct EstimatorLegConfig {
  std::string sole_link;
  std::vector<std::string> joint_names;
};

/// Every parameter of a JointMotionEstimator. Standard deviations are per motion cycle.
struct JointMotionEstimatorConfig {
  double cycle_time = 0.0;              ///< [s] motion cycle T
  int command_delay_cycles = 0;         ///< [cycles] command → measured angle
  double position_stddev = 0.0;         ///< [rad] process noise σ of Δθ per cycle
  double velocity_stddev = 0.0;         ///< [rad/s] process noise σ of Δθ̇ per cycle
  double acceleration_stddev = 0.0;     ///< [rad/s²] process noise σ of Δθ̈ per cycle
  double measurement_variance = 0.0;    ///< [rad²] joint-angle sensor variance r
  double gyro_stddev = 0.0;             ///< [rad/s] gyro noise σ per axis
  int gyro_axes = 3;                    ///< 2 (x, y: NAO V4) or 3 (V5, V6)
  double gyro_range = 0.0;              ///< [rad/s] a used axis beyond ±range is rejected
  double limit_margin = 0.0;            ///< [rad] angles beyond the limits by more than this are rejected
  std::vector<double> lower_limits;     ///< [rad] per coordinate
  std::vector<double> upper_limits;     ///< [rad] per coordinate
  double initial_position_stddev = 0.0;      ///< [rad] σ of Δθ after reset
  double initial_velocity_stddev = 0.0;      ///< [rad/s] σ of Δθ̇ after reset
  double initial_acceleration_stddev = 0.0;  ///< [rad/s²] σ of Δθ̈ after reset
  std::string imu_link;                 ///< link the gyro is fixed to
  std::array<EstimatorLegConfig, 2> legs;
  int support_leg = 0;                  ///< index into legs whose filter takes the gyro
};

/// kLegCoordinates: joints per leg (6 for the NAO); kMaxDelay: largest command delay [cycles] (Wenk: 10).
template <typename Scalar, int kLegCoordinates = 6, int kMaxDelay = 10>
class JointMotionEstimator
    : public DelayedCommandEstimate<JointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>, Scalar, kMaxDelay> {
  static_assert(kMaxDelay >= 1, "the delay buffer must hold at least the two commands before the newest");
  static constexpr int kLegStates = 3 * kLegCoordinates;
  using Base = DelayedCommandEstimate<JointMotionEstimator, Scalar, kMaxDelay>;
  friend Base;

 public:
  using VectorX = typename Base::VectorX;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using GyroJacobian = typename SupportLegGyroModel<Scalar, kLegCoordinates>::Jacobian;

  /// Throws std::invalid_argument naming the first bad value of `config`.
  JointMotionEstimator(const Model<Scalar>& model, const JointMotionEstimatorConfig& config);

  /// The constructor's checks of `config` for `model` (std::invalid_argument naming the first bad value).
  static JointMotionEstimatorConfig validatedConfig(const Model<Scalar>& model, const JointMotionEstimatorConfig& config) {
    return validated(model, config);
  }

  /// One motion cycle: `command` is this cycle's target angles, `measured` the joint-angle sensors, `gyro` the
  /// IMU link's angular velocity in its frame [rad/s] (with 2 axes, z is ignored and may be NaN). The first call
  /// without a reset() starts from `command`. DimensionMismatch / InvalidInput (non-finite command): nothing
  /// changes. SensorRejected: some sensor value was not used (see rejectedJointCount(), gyroUsed()); the estimate
  /// is still the filters' prediction for the rest.
  // Wenk & Röfer 2014, Sect. 3.1; Belanger 1992
  Status update(const Eigen::Ref<const VectorX>& command, const Eigen::Ref<const VectorX>& measured,
                const Eigen::Ref<const Vector3>& gyro) noexcept;

  /// Chooses the leg whose filter takes the gyro (index into the configured legs); InvalidInput if not 0 or 1.
  Status setSupportLeg(int leg) noexcept {
    if (leg != 0 && leg != 1) {
      return Status::InvalidInput;
    }
    support_leg_ = leg;
    composeEstimate();
    return Status::Ok;
  }
  int supportLeg() const noexcept { return support_leg_; }

  /// position() … commandedAcceleration(), rejectedJointCount(), gyroUsed(), reset(), setCommandDelay():
  /// DelayedCommandEstimate.

  const Model<Scalar>& model() const noexcept { return model_; }
  const JointMotionEstimatorConfig& config() const noexcept { return config_; }
  const SupportLegGyroModel<Scalar, kLegCoordinates>& gyroModel(int leg) const noexcept {
    return gyro_models_[static_cast<std::size_t>(leg)];
  }
  /// The combined filter of leg 0 or 1: state (Δθ_i, Δθ̇_i, Δθ̈_i) of leg joint i at rows 3i..3i+2.
  const KalmanFilter<Scalar, kLegStates>& legFilter(int leg) const noexcept {
    return leg_filters_[static_cast<std::size_t>(leg)];
  }

 private:
  using LegMeasurementCovariance = Eigen::Matrix<Scalar, kLegCoordinates, kLegCoordinates>;

  int legSlot(int leg, Eigen::Index coordinate) const noexcept {
    return leg_slot_[static_cast<std::size_t>(2 * coordinate + leg)];
  }

  static JointMotionEstimatorConfig validated(const Model<Scalar>& model, const JointMotionEstimatorConfig& config);

  void resetFilters() noexcept;

  // True if the gyro was used (it is never used for a non-finite or out-of-range value). An extended-filter
  // update: ω = imu_J_leg(θ) θ̇ linearised at the estimate (θ̂, θ̂̇) in both the angles and the rates,
  //   ω_gyro − J θ̇_c + D Δθ̂ = D Δθ + J Δθ̇ + v,  J = imu_J_leg(θ̂),  D = ∂ω/∂θ at θ̂̇.
  // Without D (J alone, as if J did not depend on the angles) an angle error e leaves a gyro residual D e that the
  // precise gyro forces into the rates, which integrate into a larger e: the loop diverged on the simulated plant.
  bool updateWithGyro(const Eigen::Ref<const Vector3>& gyro) noexcept;

  // θ = θ_c + Δθ (and rates), each coordinate from its owning filter.
  void composeEstimate() noexcept;

  Model<Scalar> model_;
  Workspace<Scalar> workspace_;
  JointMotionEstimatorConfig config_;
  std::array<SupportLegGyroModel<Scalar, kLegCoordinates>, 2> gyro_models_;
  std::array<KalmanFilter<Scalar, kLegStates>, 2> leg_filters_;
  std::vector<KalmanFilter<Scalar, 3>, Eigen::aligned_allocator<KalmanFilter<Scalar, 3>>> joint_filters_;
  std::vector<Eigen::Index> joint_filter_coordinate_;
  std::vector<int> joint_filter_of_;
  std::vector<int> leg_slot_;  // [2·coordinate + leg] → slot in that leg, or −1
  std::vector<bool> accepted_;

  Eigen::Matrix<Scalar, 3, 3> joint_f_;
  Eigen::Matrix<Scalar, 3, 3> joint_g_;  // Q = G Gᵀ = diag(σ_pos², σ_vel², σ_acc²)
  Eigen::Matrix<Scalar, 3, 3> joint_p0_;
  Eigen::Matrix<Scalar, 1, 3> joint_h_ = Eigen::Matrix<Scalar, 1, 3>(Scalar(1), Scalar(0), Scalar(0));
  Eigen::Matrix<Scalar, 1, 1> joint_r_;
  Eigen::Matrix<Scalar, kLegStates, kLegStates> leg_f_;
  Eigen::Matrix<Scalar, kLegStates, kLegStates> leg_g_;
  Eigen::Matrix<Scalar, kLegStates, kLegStates> leg_p0_;
  Eigen::Matrix<Scalar, kLegCoordinates, kLegStates> leg_h_;
  LegMeasurementCovariance leg_r_;
  Scalar gyro_variance_ = Scalar(0);
  int gyro_axes_ = 3;

  VectorX lower_;
  VectorX upper_;
  Scalar margin_ = Scalar(0);
  Scalar gyro_range_ = Scalar(0);
  int support_leg_ = 0;
};

// The members that a construction or a cycle runs, defined after the class so that an explicit instantiation
// declaration (end of file) keeps them out of a program that takes them from an instance library.

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
JointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::JointMotionEstimator(const Model<Scalar>& model,
                                                           const JointMotionEstimatorConfig& config)
    : Base(model.numCoordinates(), validated(model, config).command_delay_cycles, config.cycle_time),
      model_(model),
      workspace_(model_),
      config_(config),
      gyro_models_{SupportLegGyroModel<Scalar, kLegCoordinates>(model_, config.legs[0].sole_link, config.imu_link,
                                                                config.legs[0].joint_names),
                   SupportLegGyroModel<Scalar, kLegCoordinates>(model_, config.legs[1].sole_link, config.imu_link,
                                                                config.legs[1].joint_names)} {
  const Eigen::Index n = model_.numCoordinates();
  lower_ = Eigen::Map<const Eigen::VectorXd>(config.lower_limits.data(), n).cast<Scalar>();
  upper_ = Eigen::Map<const Eigen::VectorXd>(config.upper_limits.data(), n).cast<Scalar>();
  margin_ = static_cast<Scalar>(config.limit_margin);
  gyro_range_ = static_cast<Scalar>(config.gyro_range);
  support_leg_ = config.support_leg;

  // Which filter owns each coordinate: leg slots first (a coordinate may be in both legs), else a joint filter.
  leg_slot_.assign(static_cast<std::size_t>(2 * n), -1);
  for (int leg = 0; leg < 2; ++leg) {
    for (int i = 0; i < kLegCoordinates; ++i) {
      leg_slot_[static_cast<std::size_t>(2 * gyro_models_[static_cast<std::size_t>(leg)].coordinate(i) + leg)] = i;
    }
  }
  joint_filter_of_.assign(static_cast<std::size_t>(n), -1);
  for (Eigen::Index c = 0; c < n; ++c) {
    if (legSlot(0, c) < 0 && legSlot(1, c) < 0) {
      joint_filter_of_[static_cast<std::size_t>(c)] = static_cast<int>(joint_filter_coordinate_.size());
      joint_filter_coordinate_.push_back(c);
    }
  }
  joint_filters_.resize(joint_filter_coordinate_.size());

  const Scalar t = this->cycleTime();
  joint_f_ << Scalar(1), t, Scalar(0.5) * t * t, Scalar(0), Scalar(1), t, Scalar(0), Scalar(0), Scalar(1);
  const Eigen::Matrix<Scalar, 3, 1> process_variance(
      static_cast<Scalar>(config.position_stddev * config.position_stddev),
      static_cast<Scalar>(config.velocity_stddev * config.velocity_stddev),
      static_cast<Scalar>(config.acceleration_stddev * config.acceleration_stddev));
  joint_g_ = process_variance.cwiseSqrt().asDiagonal();
  const Eigen::Matrix<Scalar, 3, 1> initial_variance(
      static_cast<Scalar>(config.initial_position_stddev * config.initial_position_stddev),
      static_cast<Scalar>(config.initial_velocity_stddev * config.initial_velocity_stddev),
      static_cast<Scalar>(config.initial_acceleration_stddev * config.initial_acceleration_stddev));
  joint_p0_ = initial_variance.asDiagonal();
  leg_f_.setZero();
  leg_g_.setZero();
  leg_p0_.setZero();
  leg_h_.setZero();
  for (int i = 0; i < kLegCoordinates; ++i) {
    leg_f_.template block<3, 3>(3 * i, 3 * i) = joint_f_;
    leg_g_.template block<3, 3>(3 * i, 3 * i) = joint_g_;
    leg_p0_.template block<3, 3>(3 * i, 3 * i) = joint_p0_;
    leg_h_(i, 3 * i) = Scalar(1);
  }
  const Scalar r = static_cast<Scalar>(config.measurement_variance);
  joint_r_(0, 0) = r;
  leg_r_ = r * LegMeasurementCovariance::Identity();
  gyro_variance_ = static_cast<Scalar>(config.gyro_stddev * config.gyro_stddev);
  gyro_axes_ = config.gyro_axes;

  accepted_.assign(static_cast<std::size_t>(n), false);
  resetFilters();
}

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
Status JointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::update(const Eigen::Ref<const VectorX>& command,
                                                                      const Eigen::Ref<const VectorX>& measured,
                                                                      const Eigen::Ref<const Vector3>& gyro) noexcept {
  const Status begun = this->beginCycle(command, measured);
  if (begun != Status::Ok) {
    return begun;
  }
  const Eigen::Index n = model_.numCoordinates();
  int rejected_joints = 0;
  for (Eigen::Index c = 0; c < n; ++c) {
    const Scalar value = measured(c);
    const bool ok = isFinite(value) && value >= lower_(c) - margin_ && value <= upper_(c) + margin_;
    accepted_[static_cast<std::size_t>(c)] = ok;
    rejected_joints += ok ? 0 : 1;
  }
  bool all_used = rejected_joints == 0;
  const VectorX& commanded_q = this->commandedPosition();

  for (std::size_t k = 0; k < joint_filters_.size(); ++k) {
    auto& filter = joint_filters_[k];
    const Eigen::Index c = joint_filter_coordinate_[k];
    filter.predictWithNoiseFactor(joint_f_, joint_g_);
    if (accepted_[static_cast<std::size_t>(c)]) {
      const Eigen::Matrix<Scalar, 1, 1> z(measured(c) - commanded_q(c));
      all_used = filter.update(z, joint_h_, joint_r_) == Status::Ok && all_used;
    }
  }
  for (int leg = 0; leg < 2; ++leg) {
    auto& filter = leg_filters_[static_cast<std::size_t>(leg)];
    const auto& gyro_model = gyro_models_[static_cast<std::size_t>(leg)];
    filter.predictWithNoiseFactor(leg_f_, leg_g_);
    bool leg_accepted = true;
    Eigen::Matrix<Scalar, kLegCoordinates, 1> z;
    for (int i = 0; i < kLegCoordinates; ++i) {
      const Eigen::Index c = gyro_model.coordinate(i);
      leg_accepted = leg_accepted && accepted_[static_cast<std::size_t>(c)];
      z(i) = leg_accepted ? measured(c) - commanded_q(c) : Scalar(0);
    }
    if (leg_accepted) {
      all_used = filter.update(z, leg_h_, leg_r_) == Status::Ok && all_used;
    }
  }

  const bool gyro_used = updateWithGyro(gyro);
  this->recordSensorUse(rejected_joints, gyro_used);
  all_used = all_used && gyro_used;
  composeEstimate();
  return all_used ? Status::Ok : Status::SensorRejected;
}

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
JointMotionEstimatorConfig JointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::validated(
    const Model<Scalar>& model, const JointMotionEstimatorConfig& config) {
  const std::string where = "kickdyn::JointMotionEstimator: ";
  auto positive = [&](double value, const char* name) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw std::invalid_argument(where + name + " = " + std::to_string(value) + " must be positive and finite");
    }
  };
  positive(config.cycle_time, "cycle_time");
  positive(config.position_stddev, "position_stddev");
  positive(config.velocity_stddev, "velocity_stddev");
  positive(config.acceleration_stddev, "acceleration_stddev");
  positive(config.measurement_variance, "measurement_variance");
  positive(config.gyro_stddev, "gyro_stddev");
  positive(config.gyro_range, "gyro_range");
  positive(config.initial_position_stddev, "initial_position_stddev");
  positive(config.initial_velocity_stddev, "initial_velocity_stddev");
  positive(config.initial_acceleration_stddev, "initial_acceleration_stddev");
  if (config.command_delay_cycles < 0 || config.command_delay_cycles > kMaxDelay) {
    throw std::invalid_argument(where + "command_delay_cycles = " + std::to_string(config.command_delay_cycles) +
                                " outside 0.." + std::to_string(kMaxDelay));
  }
  if (config.gyro_axes != 2 && config.gyro_axes != 3) {
    throw std::invalid_argument(where + "gyro_axes = " + std::to_string(config.gyro_axes) + " must be 2 or 3");
  }
  if (!(std::isfinite(config.limit_margin) && config.limit_margin >= 0.0)) {
    throw std::invalid_argument(where + "limit_margin = " + std::to_string(config.limit_margin) +
                                " must be non-negative and finite");
  }
  if (config.support_leg != 0 && config.support_leg != 1) {
    throw std::invalid_argument(where + "support_leg = " + std::to_string(config.support_leg) + " must be 0 or 1");
  }
  const auto n = static_cast<std::size_t>(model.numCoordinates());
  if (config.lower_limits.size() != n || config.upper_limits.size() != n) {
    throw std::invalid_argument(where + "joint limits given for " + std::to_string(config.lower_limits.size()) +
                                " / " + std::to_string(config.upper_limits.size()) + " coordinates, model has " +
                                std::to_string(n));
  }
  for (std::size_t c = 0; c < n; ++c) {
    const double lower = config.lower_limits[c];
    const double upper = config.upper_limits[c];
    if (std::isnan(lower) || std::isnan(upper) || lower > upper) {
      throw std::invalid_argument(where + "limits of '" + model.coordinateName(static_cast<Eigen::Index>(c)) +
                                  "' [" + std::to_string(lower) + ", " + std::to_string(upper) + "] are invalid");
    }
  }
  model.requireLink(config.imu_link);
  return config;
}

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
void JointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::resetFilters() noexcept {
  for (auto& filter : joint_filters_) {
    filter.reset(Eigen::Matrix<Scalar, 3, 1>::Zero(), joint_p0_);
  }
  for (auto& filter : leg_filters_) {
    filter.reset(Eigen::Matrix<Scalar, kLegStates, 1>::Zero(), leg_p0_);
  }
}

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
bool JointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::updateWithGyro(
    const Eigen::Ref<const Vector3>& gyro) noexcept {
  for (int axis = 0; axis < gyro_axes_; ++axis) {
    if (!isFinite(gyro(axis)) || gyro(axis) > gyro_range_ || gyro(axis) < -gyro_range_) {
      return false;
    }
  }
  composeEstimate();
  const auto& gyro_model = gyro_models_[static_cast<std::size_t>(support_leg_)];
  GyroJacobian imu_J_leg;
  if (gyro_model.compute(model_, workspace_, this->position(), imu_J_leg) != Status::Ok) {
    return false;
  }
  auto& filter = leg_filters_[static_cast<std::size_t>(support_leg_)];
  Eigen::Matrix<Scalar, kLegCoordinates, 1> commanded_rates;
  Eigen::Matrix<Scalar, kLegCoordinates, 1> estimated_rates;
  Eigen::Matrix<Scalar, kLegCoordinates, 1> angle_differences;
  for (int i = 0; i < kLegCoordinates; ++i) {
    const Eigen::Index c = gyro_model.coordinate(i);
    commanded_rates(i) = this->commandedVelocity()(c);
    estimated_rates(i) = this->velocity()(c);
    angle_differences(i) = filter.state()(3 * i);
  }
  GyroJacobian domega_dtheta;
  gyro_model.angleJacobian(imu_J_leg, estimated_rates, domega_dtheta);
  const Vector3 z = gyro - imu_J_leg * commanded_rates + domega_dtheta * angle_differences;
  Eigen::Matrix<Scalar, 3, kLegStates> h = Eigen::Matrix<Scalar, 3, kLegStates>::Zero();
  for (int i = 0; i < kLegCoordinates; ++i) {
    h.col(3 * i) = domega_dtheta.col(i);
    h.col(3 * i + 1) = imu_J_leg.col(i);
  }
  if (gyro_axes_ == 2) {
    const Eigen::Matrix<Scalar, 2, 1> z2 = z.template head<2>();
    const Eigen::Matrix<Scalar, 2, kLegStates> h2 = h.template topRows<2>();
    const Eigen::Matrix<Scalar, 2, 2> r2 = gyro_variance_ * Eigen::Matrix<Scalar, 2, 2>::Identity();
    return filter.update(z2, h2, r2) == Status::Ok;
  }
  const Eigen::Matrix<Scalar, 3, 3> r3 = gyro_variance_ * Eigen::Matrix<Scalar, 3, 3>::Identity();
  return filter.update(z, h, r3) == Status::Ok;
}

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
void JointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::composeEstimate() noexcept {
  const Eigen::Index n = model_.numCoordinates();
  for (Eigen::Index c = 0; c < n; ++c) {
    Eigen::Matrix<Scalar, 3, 1> difference;
    const int joint_filter = joint_filter_of_[static_cast<std::size_t>(c)];
    if (joint_filter >= 0) {
      difference = joint_filters_[static_cast<std::size_t>(joint_filter)].state();
    } else {
      const int leg = legSlot(support_leg_, c) >= 0 ? support_leg_ : 1 - support_leg_;
      difference = leg_filters_[static_cast<std::size_t>(leg)].state().template segment<3>(3 * legSlot(leg, c));
    }
    this->setEstimate(c, difference);
  }
}

}  // namespace kickdyn

// Compiled once where a program says so (as kick_engine.hpp does for the engine): with KICKDYN_EXTERN_CORE_DOUBLE or
// _FLOAT a program takes these members from the instance library it links (src/precompiled_core.cpp,
// tests/support/core_instance.cpp; docs/benchmarks.md, "Build and CI time").
#ifdef KICKDYN_EXTERN_CORE_DOUBLE
namespace kickdyn {
extern template class JointMotionEstimator<double>;
}  // namespace kickdyn
#endif
#ifdef KICKDYN_EXTERN_CORE_FLOAT
namespace kickdyn {
extern template class JointMotionEstimator<float>;
}  // namespace kickdyn
#endif
