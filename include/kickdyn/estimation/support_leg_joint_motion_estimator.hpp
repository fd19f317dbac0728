/// @file support_leg_joint_motion_estimator.hpp
/// The joint-motion estimator of Wenk & Röfer 2014, Sect. 3.1 for a fixed support leg, built for the motion cycle:
/// one combined filter for the support leg that takes the torso gyro, one 3-state filter for every other joint
/// (the kick leg's included), all DifferenceFilters (block-diagonal prediction, sequential scalar Joseph updates).
///
/// The same model and configuration as JointMotionEstimator (joint_motion_estimator.hpp, docs/estimation.md):
/// θ_c, θ̇_c, θ̈_c from the delayed commands (commandedMotion()), filters on d = actual − commanded per joint, the
/// angles measured with variance r, the gyro an extended-filter measurement of the support leg,
///   ω_gyro − J θ̇_c + D Δθ̂ = D Δθ + J Δθ̇ + v,  J = imu_J_leg(θ̂),  D = ∂ω/∂θ_leg at θ̂̇,
/// with 2 (NAO V4) or 3 gyro axes. What differs: JointMotionEstimator keeps a combined filter for both legs (for a
/// support leg that changes at run time) in square-root form with block updates; here only
/// config.legs[config.support_leg] has one, and each joint angle of it is its own scalar update, so a rejected angle
/// skips only itself. Where a coordinate belongs to both legs (the NAO's HipYawPitch) the support leg's filter has it.
///
/// Units: rad, rad/s, rad/s², s; q in the Model's coordinate order; gyro in the IMU link's frame. Bad sensor values
/// (NaN/Inf, angles beyond the limits by more than the margin, a gyro axis beyond its range) are not used: the
/// filters concerned only predict, update() returns SensorRejected and every estimate stays finite. Configuration
/// is validated in the constructor (std::invalid_argument); update() is noexcept and allocates nothing.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/estimation/delayed_command_estimate.hpp"
#include "kickdyn/estimation/difference_filter.hpp"
#include "kickdyn/estimation/joint_motion_estimator.hpp"
#include "kickdyn/estimation/support_leg_gyro_model.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/status.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace kickdyn {

template <typename Scalar, int kLegCoordinates = 6, int kMaxDelay = 10>
class SupportLegJointMotionEstimator
    : public DelayedCommandEstimate<SupportLegJointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>, Scalar,
                                    kMaxDelay> {
  using Base = DelayedCommandEstimate<SupportLegJointMotionEstimator, Scalar, kMaxDelay>;
  friend Base;

 public:
  using VectorX = typename Base::VectorX;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using LegFilter = DifferenceFilter<Scalar, kLegCoordinates>;
  using JointFilter = DifferenceFilter<Scalar, 1>;

  /// Throws std::invalid_argument naming the first bad value of `config` (the checks of JointMotionEstimator).
  SupportLegJointMotionEstimator(const Model<Scalar>& model, const JointMotionEstimatorConfig& config);

  /// One motion cycle: `command` this cycle's target angles, `measured` the joint-angle sensors, `gyro` the IMU
  /// link's angular velocity in its frame [rad/s] (z ignored with 2 axes). DimensionMismatch / InvalidInput (a
  /// non-finite command): nothing changes. SensorRejected: some value was not used (rejectedJointCount(),
  /// gyroUsed()), the rest of the estimate is the filters' prediction and update.
  // Wenk & Röfer 2014, Sect. 3.1; Belanger 1992
  Status update(const Eigen::Ref<const VectorX>& command, const Eigen::Ref<const VectorX>& measured,
                const Eigen::Ref<const Vector3>& gyro) noexcept;

  /// position() … commandedAcceleration(), rejectedJointCount(), gyroUsed(), reset(), setCommandDelay():
  /// DelayedCommandEstimate.
  const JointMotionEstimatorConfig& config() const noexcept { return config_; }
  const SupportLegGyroModel<Scalar, kLegCoordinates>& gyroModel() const noexcept { return gyro_model_; }
  /// The support leg's filter: (Δθ_i, Δθ̇_i, Δθ̈_i) of leg joint i at rows 3i..3i+2.
  const LegFilter& legFilter() const noexcept { return leg_filter_; }

 private:
  static JointMotionEstimatorConfig checked(const Model<Scalar>& model, const JointMotionEstimatorConfig& config) {
    return JointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::validatedConfig(model, config);
  }

  void resetFilters() noexcept {
    leg_filter_.reset();
    for (auto& filter : joint_filters_) {
      filter.reset();
    }
  }

  // True if the gyro was used: one scalar update per axis, linearised at the estimate after the angle updates.
  bool updateWithGyro(const Eigen::Ref<const Vector3>& gyro) noexcept;

  // θ = θ_c + Δθ (and rates), each coordinate from its filter.
  void composeEstimate() noexcept;

  Model<Scalar> model_;
  Workspace<Scalar> workspace_;
  JointMotionEstimatorConfig config_;
  SupportLegGyroModel<Scalar, kLegCoordinates> gyro_model_;
  LegFilter leg_filter_;
  std::vector<JointFilter, Eigen::aligned_allocator<JointFilter>> joint_filters_;
  std::vector<int> leg_slot_;         // [coordinate] → slot in the support leg, or −1
  std::vector<int> joint_filter_of_;  // [coordinate] → joint filter, or −1
  VectorX lower_, upper_;
  Scalar margin_ = Scalar(0);
  Scalar gyro_range_ = Scalar(0);
  Scalar angle_variance_ = Scalar(0);
  Scalar gyro_variance_ = Scalar(0);
};

// The members that a construction or a cycle runs, defined after the class so that an explicit instantiation
// declaration (end of file) keeps them out of a program that takes them from an instance library.

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
SupportLegJointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::SupportLegJointMotionEstimator(
    const Model<Scalar>& model, const JointMotionEstimatorConfig& config)
    : Base(model.numCoordinates(), checked(model, config).command_delay_cycles, config.cycle_time),
      model_(model),
      workspace_(model_),
      config_(config),
      gyro_model_(model_, config.legs[static_cast<std::size_t>(config.support_leg)].sole_link, config.imu_link,
                  config.legs[static_cast<std::size_t>(config.support_leg)].joint_names) {
  const Eigen::Index n = model_.numCoordinates();
  lower_ = Eigen::Map<const Eigen::VectorXd>(config.lower_limits.data(), n).cast<Scalar>();
  upper_ = Eigen::Map<const Eigen::VectorXd>(config.upper_limits.data(), n).cast<Scalar>();
  margin_ = static_cast<Scalar>(config.limit_margin);
  gyro_range_ = static_cast<Scalar>(config.gyro_range);
  angle_variance_ = static_cast<Scalar>(config.measurement_variance);
  gyro_variance_ = static_cast<Scalar>(config.gyro_stddev * config.gyro_stddev);
  const Vector3 process(static_cast<Scalar>(config.position_stddev), static_cast<Scalar>(config.velocity_stddev),
                        static_cast<Scalar>(config.acceleration_stddev));
  const Vector3 initial(static_cast<Scalar>(config.initial_position_stddev),
                        static_cast<Scalar>(config.initial_velocity_stddev),
                        static_cast<Scalar>(config.initial_acceleration_stddev));
  leg_filter_.configure(this->cycleTime(), process, initial);
  leg_slot_.assign(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < kLegCoordinates; ++i) {
    leg_slot_[static_cast<std::size_t>(gyro_model_.coordinate(i))] = i;
  }
  joint_filter_of_.assign(static_cast<std::size_t>(n), -1);
  for (Eigen::Index c = 0; c < n; ++c) {
    if (leg_slot_[static_cast<std::size_t>(c)] < 0) {
      joint_filter_of_[static_cast<std::size_t>(c)] = static_cast<int>(joint_filters_.size());
      joint_filters_.emplace_back();
      joint_filters_.back().configure(this->cycleTime(), process, initial);
    }
  }
}

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
Status SupportLegJointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::update(
    const Eigen::Ref<const VectorX>& command, const Eigen::Ref<const VectorX>& measured,
    const Eigen::Ref<const Vector3>& gyro) noexcept {
  const Status begun = this->beginCycle(command, measured);
  if (begun != Status::Ok) {
    return begun;
  }
  const Eigen::Index n = model_.numCoordinates();
  int rejected_joints = 0;
  bool all_used = true;
  const VectorX& commanded_q = this->commandedPosition();
  leg_filter_.predict();
  for (auto& filter : joint_filters_) {
    filter.predict();
  }
  for (Eigen::Index c = 0; c < n; ++c) {
    const Scalar value = measured(c);
    if (!(isFinite(value) && value >= lower_(c) - margin_ && value <= upper_(c) + margin_)) {
      ++rejected_joints;
      continue;
    }
    const Scalar z = value - commanded_q(c);
    const int slot = leg_slot_[static_cast<std::size_t>(c)];
    const Status status =
        slot >= 0 ? leg_filter_.updateAngle(slot, z, angle_variance_)
                  : joint_filters_[static_cast<std::size_t>(joint_filter_of_[static_cast<std::size_t>(c)])]
                        .updateAngle(0, z, angle_variance_);
    all_used = all_used && status == Status::Ok;
  }
  const bool gyro_used = updateWithGyro(gyro);
  this->recordSensorUse(rejected_joints, gyro_used);
  composeEstimate();
  return all_used && rejected_joints == 0 && gyro_used ? Status::Ok : Status::SensorRejected;
}

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
bool SupportLegJointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::updateWithGyro(
    const Eigen::Ref<const Vector3>& gyro) noexcept {
  const int axes = config_.gyro_axes;
  for (int axis = 0; axis < axes; ++axis) {
    if (!isFinite(gyro(axis)) || gyro(axis) > gyro_range_ || gyro(axis) < -gyro_range_) {
      return false;
    }
  }
  composeEstimate();
  typename SupportLegGyroModel<Scalar, kLegCoordinates>::Jacobian imu_J_leg, domega_dtheta;
  if (gyro_model_.compute(model_, workspace_, this->position(), imu_J_leg) != Status::Ok) {
    return false;
  }
  Eigen::Matrix<Scalar, kLegCoordinates, 1> commanded_rates, estimated_rates, angle_differences;
  for (int i = 0; i < kLegCoordinates; ++i) {
    const Eigen::Index c = gyro_model_.coordinate(i);
    commanded_rates(i) = this->commandedVelocity()(c);
    estimated_rates(i) = this->velocity()(c);
    angle_differences(i) = static_cast<Scalar>(leg_filter_.state()(3 * i));
  }
  gyro_model_.angleJacobian(imu_J_leg, estimated_rates, domega_dtheta);
  const Vector3 z = gyro - imu_J_leg * commanded_rates + domega_dtheta * angle_differences;
  bool used = true;
  for (int axis = 0; axis < axes; ++axis) {
    typename LegFilter::Row h = LegFilter::Row::Zero();
    for (int i = 0; i < kLegCoordinates; ++i) {
      h(3 * i) = static_cast<double>(domega_dtheta(axis, i));
      h(3 * i + 1) = static_cast<double>(imu_J_leg(axis, i));
    }
    used = leg_filter_.update(h, z(axis), gyro_variance_) == Status::Ok && used;
  }
  return used;
}

template <typename Scalar, int kLegCoordinates, int kMaxDelay>
void SupportLegJointMotionEstimator<Scalar, kLegCoordinates, kMaxDelay>::composeEstimate() noexcept {
  const Eigen::Index n = model_.numCoordinates();
  for (Eigen::Index c = 0; c < n; ++c) {
    const int slot = leg_slot_[static_cast<std::size_t>(c)];
    const Eigen::Matrix<double, 3, 1> d =
        slot >= 0 ? leg_filter_.joint(slot)
                  : joint_filters_[static_cast<std::size_t>(joint_filter_of_[static_cast<std::size_t>(c)])].joint(0);
    this->setEstimate(c, d);
  }
}

}  // namespace kickdyn

// Compiled once where a program says so (as kick_engine.hpp does for the engine): with KICKDYN_EXTERN_CORE_DOUBLE or
// _FLOAT a program takes these members from the instance library it links (src/precompiled_core.cpp,
// tests/support/core_instance.cpp; docs/benchmarks.md, "Build and CI time").
#ifdef KICKDYN_EXTERN_CORE_DOUBLE
namespace kickdyn {
extern template class SupportLegJointMotionEstimator<double>;
}  // namespace kickdyn
#endif
#ifdef KICKDYN_EXTERN_CORE_FLOAT
namespace kickdyn {
extern template class SupportLegJointMotionEstimator<float>;
}  // namespace kickdyn
#endif
