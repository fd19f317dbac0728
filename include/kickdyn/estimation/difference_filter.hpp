/// @file difference_filter.hpp
/// The Kalman filter of J joints' command–joint differences d_j = (Δθ_j, Δθ̇_j, Δθ̈_j) with the structure of Wenk &
/// Röfer 2014, Sect. 3.1 exploited: a block-diagonal prediction and sequential scalar measurement updates.
///
/// Model (per cycle T, the same for every joint): d_j ← F d_j + w_j, F = [1 T T²/2; 0 1 T; 0 0 1],
/// Q_j = diag(σ_pos², σ_vel², σ_acc²); joint j at rows 3j..3j+2. A measurement is one scalar z = h·d + v, v ~ N(0, r):
/// a joint angle (h = e_{3j}) or one gyro axis (a dense row); uncorrelated scalars applied one after another equal
/// the batch update. Costs: predict() 4·J row or column operations of length 3J instead of the (3J)³ of a dense
/// F P Fᵀ, a scalar update O((3J)²) (no factorisation, no matrix inverse), against the O((3J)³) triangularisations of
/// the square-root KalmanFilter (kalman_filter.hpp).
///
/// Numerics: the covariance P is stored dense and symmetric in double whatever Scalar is (with Wenk's noise P spans
/// 1e-12..3, far beyond float's 1/ε ≈ 1.7e7: a float P loses definiteness to rounding, see docs/estimation.md). The
/// prediction applies F's two row and two column operations per joint in place (F P Fᵀ without a product). The
/// scalar update with the optimal gain k = u / s, u = P hᵀ, s = h u + r, is P⁺ = P − u uᵀ / s (the Joseph form
/// (I − k h)P(I − k h)ᵀ + r k kᵀ equals it for this k), applied in place as P − w wᵀ, w = u / √s, which keeps P
/// exactly symmetric (no copy, no temporary matrix); an update whose s or new diagonal is not positive and finite
/// is refused with x and P unchanged (checked before P is touched). Units: rad, rad/s, rad/s², s. No allocation.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

#include <cmath>

namespace kickdyn {

template <typename Scalar, int kJoints>
class DifferenceFilter {
  static_assert(kJoints >= 1, "at least one joint");

 public:
  static constexpr int kStates = 3 * kJoints;
  using Work = double;
  using State = Eigen::Matrix<Work, kStates, 1>;
  using Covariance = Eigen::Matrix<Work, kStates, kStates>;
  using Row = Eigen::Matrix<Work, 1, kStates>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  DifferenceFilter() noexcept { configure(Scalar(0.01), Vector3::Ones(), Vector3::Ones()); }

  /// Cycle T [s], process σ per cycle (Δθ, Δθ̇, Δθ̈) and the σ after reset(); all positive (not checked here: the
  /// estimator validates its configuration).
  void configure(Scalar cycle_time, const Vector3& process_stddev, const Vector3& initial_stddev) noexcept {
    const Work t = static_cast<Work>(cycle_time);
    f_ << 1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0;
    q_ = process_stddev.template cast<Work>().array().square().matrix();
    p0_ = initial_stddev.template cast<Work>().array().square().matrix();
    reset();
  }

  /// d = 0, P = diag(initial σ²) per joint.
  void reset() noexcept {
    x_.setZero();
    p_.setZero();
    for (int j = 0; j < kJoints; ++j) {
      p_.template block<3, 3>(3 * j, 3 * j) = p0_.asDiagonal();
    }
  }

  /// x ← F x, P ← F P Fᵀ + Q. F is block diagonal with F_j = 1 + T N + T²/2 N² (N the shift): F P is two row
  /// operations per joint (row₀ += T row₁ + T²/2 row₂, then row₁ += T row₂), (F P) Fᵀ the same on the columns; the
  /// lower triangle is then mirrored so that rounding leaves no asymmetry.
  // Wenk & Röfer 2014, Sect. 3.1 (constant-acceleration difference model)
  void predict() noexcept {
    const Work t = f_(0, 1);
    const Work half_t2 = f_(0, 2);
    for (int j = 0; j < kJoints; ++j) {
      auto d = x_.template segment<3>(3 * j);
      d(0) += t * d(1) + half_t2 * d(2);
      d(1) += t * d(2);
    }
    for (int j = 0; j < kJoints; ++j) {
      const int i = 3 * j;
      p_.row(i) += t * p_.row(i + 1) + half_t2 * p_.row(i + 2);
      p_.row(i + 1) += t * p_.row(i + 2);
    }
    for (int j = 0; j < kJoints; ++j) {
      const int i = 3 * j;
      p_.col(i) += t * p_.col(i + 1) + half_t2 * p_.col(i + 2);
      p_.col(i + 1) += t * p_.col(i + 2);
    }
    mirrorLowerTriangle();
    for (int j = 0; j < kJoints; ++j) {
      p_.template block<3, 3>(3 * j, 3 * j).diagonal() += q_;
    }
  }

  /// The angle of joint j measured: z = Δθ_j + v, variance r. SensorRejected (nothing changed) for a non-finite z
  /// or a non-positive r or a result that is not positive definite on the diagonal.
  Status updateAngle(int joint, Scalar z, Scalar r) noexcept {
    const Eigen::Index i = 3 * joint;
    const State u = p_.col(i);
    return apply(u, u(i) + static_cast<Work>(r), static_cast<Work>(z) - x_(i));
  }

  /// A dense scalar measurement z = h·d + v, variance r (a gyro axis). Statuses as updateAngle().
  Status update(const Row& h, Scalar z, Scalar r) noexcept {
    State u = State::Zero();  // P hᵀ over h's non-zero entries (the gyro's rows have a third of them zero)
    for (int i = 0; i < kStates; ++i) {
      if (h(i) != 0.0) {
        u += h(i) * p_.col(i);
      }
    }
    return apply(u, h.dot(u) + static_cast<Work>(r), static_cast<Work>(z) - h.dot(x_));
  }

  /// (Δθ, Δθ̇, Δθ̈) of joint j.
  Eigen::Matrix<Work, 3, 1> joint(int j) const noexcept { return x_.template segment<3>(3 * j); }
  const State& state() const noexcept { return x_; }
  const Covariance& covariance() const noexcept { return p_; }

 private:
  // P − w wᵀ with w = u / √s, i.e. P − u uᵀ / s: the Joseph form for the optimal k (Bucy & Joseph 1968). w_i w_j
  // and w_j w_i are the same product, so P stays exactly symmetric. P is finite on entry (every accepted update
  // is), so with w finite the result is; only the diagonal can lose positivity to rounding, and it is checked before
  // anything changes.
  Status apply(const State& u, Work s, Work innovation) noexcept {
    if (!(std::isfinite(s) && s > 0.0 && std::isfinite(innovation))) {
      return Status::SensorRejected;
    }
    const State w = u / std::sqrt(s);
    if (!(w.allFinite() && (p_.diagonal().array() - w.array().square() > 0.0).all())) {
      return Status::SensorRejected;
    }
    for (int j = 0; j < kStates; ++j) {
      p_.col(j) -= w(j) * w;
    }
    x_ += u * (innovation / s);
    return Status::Ok;
  }

  void mirrorLowerTriangle() noexcept {
    for (int j = 1; j < kStates; ++j) {
      p_.row(j - 1).tail(kStates - j) = p_.col(j - 1).tail(kStates - j).transpose();
    }
  }

  Eigen::Matrix<Work, 3, 3> f_ = Eigen::Matrix<Work, 3, 3>::Identity();
  Eigen::Matrix<Work, 3, 1> q_ = Eigen::Matrix<Work, 3, 1>::Zero();
  Eigen::Matrix<Work, 3, 1> p0_ = Eigen::Matrix<Work, 3, 1>::Ones();
  State x_ = State::Zero();
  Covariance p_ = Covariance::Identity();
};

}  // namespace kickdyn
