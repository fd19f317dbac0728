/// @file kalman_filter.hpp
/// A fixed-size linear Kalman filter: prediction with F, Q (and optionally B u), measurement update in Joseph form.
///
/// Invariant: the covariance P is symmetric positive definite after every call that returns Status::Ok, and a call
/// that returns anything else leaves the state x and P bit-identical. The measurement dimension M is a template
/// parameter of update(), fixed by the sizes of z, H and R, so one filter can take measurement blocks of different
/// sizes in one cycle (a sequential update of uncorrelated blocks equals the batch update). No allocation: all
/// matrices are fixed-size. Units are whatever the caller's model uses.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

namespace kickdyn {

template <typename Scalar, int N>
class KalmanFilter {
  static_assert(N > 0, "KalmanFilter needs a fixed, positive state dimension");

 public:
  using State = Eigen::Matrix<Scalar, N, 1>;
  using Covariance = Eigen::Matrix<Scalar, N, N>;
  static constexpr int kStateDimension = N;

  KalmanFilter() noexcept : x_(State::Zero()), p_(Covariance::Identity()) {}

  const State& state() const noexcept { return x_; }
  const Covariance& covariance() const noexcept { return p_; }

  /// Sets x and P. Refused (InvalidInput, nothing changed) for non-finite values or a P that is not symmetric
  /// positive definite; P is symmetrised before it is stored.
  template <typename DerivedX, typename DerivedP>
  Status reset(const Eigen::MatrixBase<DerivedX>& x, const Eigen::MatrixBase<DerivedP>& p) noexcept {
    const State x_new = x;
    const Covariance p_new = symmetric(p);
    if (!allFinite(x_new) || !isPositiveDefinite(p_new)) {
      return Status::InvalidInput;
    }
    x_ = x_new;
    p_ = p_new;
    return Status::Ok;
  }

  /// x ← F x, P ← F P Fᵀ + Q. Refused (InvalidInput) for non-finite F or Q, (NotPositiveDefinite) if the predicted
  /// P is not positive definite (Q must be positive semi-definite).
  // Simon 2006, Sect. 5.1 (time update)
  template <typename DerivedF, typename DerivedQ>
  Status predict(const Eigen::MatrixBase<DerivedF>& f, const Eigen::MatrixBase<DerivedQ>& q) noexcept {
    return predictWith(f, q, State::Zero());
  }

  /// As predict(F, Q) with the known input: x ← F x + B u.
  // Simon 2006, Sect. 5.1 (time update with a known input)
  template <typename DerivedF, typename DerivedQ, typename DerivedB, typename DerivedU>
  Status predict(const Eigen::MatrixBase<DerivedF>& f, const Eigen::MatrixBase<DerivedQ>& q,
                 const Eigen::MatrixBase<DerivedB>& b, const Eigen::MatrixBase<DerivedU>& u) noexcept {
    if (!allFinite(b) || !allFinite(u)) {
      return Status::InvalidInput;
    }
    const State input = b * u;
    return predictWith(f, q, input);
  }

  /// Measurement update with z = H x + v, v ~ N(0, R):
  ///   S = H P Hᵀ + R, K = P Hᵀ S⁻¹, x ← x + K (z − H x), P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ.
  /// The Joseph form keeps P symmetric positive semi-definite even when K is not exactly optimal (rounding), where
  /// the short form (I − K H) P loses symmetry and definiteness on ill-conditioned problems.
  /// Refused with SensorRejected (nothing changed) if z is not finite, S is not positive definite or the updated P
  /// fails the positive-definiteness check; with InvalidInput if H or R are not finite.
  // Bucy & Joseph 1968 (Joseph-form covariance update), as in Simon 2006, Sect. 5.1
  template <typename DerivedZ, typename DerivedH, typename DerivedR>
  Status update(const Eigen::MatrixBase<DerivedZ>& z, const Eigen::MatrixBase<DerivedH>& h,
                const Eigen::MatrixBase<DerivedR>& r) noexcept {
    constexpr int M = DerivedZ::RowsAtCompileTime;
    static_assert(M > 0 && DerivedZ::ColsAtCompileTime == 1, "z must be a fixed-size column vector");
    static_assert(DerivedH::RowsAtCompileTime == M && DerivedH::ColsAtCompileTime == N, "H must be M x N");
    static_assert(DerivedR::RowsAtCompileTime == M && DerivedR::ColsAtCompileTime == M, "R must be M x M");
    using MeasurementMatrix = Eigen::Matrix<Scalar, M, N>;
    using Innovation = Eigen::Matrix<Scalar, M, 1>;
    using InnovationCovariance = Eigen::Matrix<Scalar, M, M>;

    if (!allFinite(z)) {
      return Status::SensorRejected;
    }
    if (!allFinite(h) || !allFinite(r)) {
      return Status::InvalidInput;
    }
    const MeasurementMatrix h_matrix = h;
    const InnovationCovariance r_matrix = r;
    const MeasurementMatrix hp = h_matrix * p_;
    const InnovationCovariance s = symmetric(hp * h_matrix.transpose() + r_matrix);
    const Eigen::LLT<InnovationCovariance> s_factor(s);
    if (s_factor.info() != Eigen::Success || !allFinite(s_factor.matrixLLT())) {
      return Status::SensorRejected;
    }
    // K = P Hᵀ S⁻¹, from Kᵀ = S⁻¹ (H P) because P and S are symmetric.
    const Eigen::Matrix<Scalar, N, M> gain = s_factor.solve(hp).transpose();
    const Innovation innovation = z - h_matrix * x_;
    const State x_new = x_ + gain * innovation;
    const Covariance i_kh = Covariance::Identity() - gain * h_matrix;
    const Covariance p_new = symmetric(i_kh * p_ * i_kh.transpose() + gain * r_matrix * gain.transpose());
    if (!allFinite(x_new) || !isPositiveDefinite(p_new)) {
      return Status::SensorRejected;
    }
    x_ = x_new;
    p_ = p_new;
    return Status::Ok;
  }

  /// True if `matrix` is finite and its Cholesky factorisation succeeds (symmetric positive definite).
  static bool isPositiveDefinite(const Covariance& matrix) noexcept {
    if (!allFinite(matrix)) {
      return false;
    }
    const Eigen::LLT<Covariance> factor(matrix);
    return factor.info() == Eigen::Success && allFinite(factor.matrixLLT());
  }

 private:
  template <typename Derived>
  static Eigen::Matrix<Scalar, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> symmetric(
      const Eigen::MatrixBase<Derived>& matrix) noexcept {
    const Eigen::Matrix<Scalar, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> plain = matrix;
    return Scalar(0.5) * (plain + plain.transpose());
  }

  template <typename DerivedF, typename DerivedQ>
  Status predictWith(const Eigen::MatrixBase<DerivedF>& f, const Eigen::MatrixBase<DerivedQ>& q,
                     const State& input) noexcept {
    static_assert(DerivedF::RowsAtCompileTime == N && DerivedF::ColsAtCompileTime == N, "F must be N x N");
    static_assert(DerivedQ::RowsAtCompileTime == N && DerivedQ::ColsAtCompileTime == N, "Q must be N x N");
    if (!allFinite(f) || !allFinite(q)) {
      return Status::InvalidInput;
    }
    const Covariance f_matrix = f;
    const State x_new = f_matrix * x_ + input;
    const Covariance p_new = symmetric(f_matrix * p_ * f_matrix.transpose() + q);
    if (!allFinite(x_new)) {
      return Status::InvalidInput;
    }
    if (!isPositiveDefinite(p_new)) {
      return Status::NotPositiveDefinite;
    }
    x_ = x_new;
    p_ = p_new;
    return Status::Ok;
  }

  State x_;
  Covariance p_;
};

}  // namespace kickdyn
