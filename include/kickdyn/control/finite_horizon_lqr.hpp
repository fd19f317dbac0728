/// @file finite_horizon_lqr.hpp
/// Gain of a finite-horizon discrete LQR by the backward Riccati recursion, fixed-size and allocation-free.
///
/// System x⁺ = A x + B u, stage cost xᵀQx + uᵀRu, law u = −K x. Horizon convention (Wenk & Röfer 2014, eqs. (15),
/// (16), corrected as in the project's errata): P₀ = Q and P_i = Q + AᵀP_{i−1}A − AᵀP_{i−1}B(R + BᵀP_{i−1}B)⁻¹
/// BᵀP_{i−1}A; the gain K = (R + BᵀP_kB)⁻¹BᵀP_kA built from P_k is the optimal FIRST gain of the (k+1)-stage problem
///     min Σ_{t=0..k} (x_tᵀQx_t + u_tᵀRu_t) + x_{k+1}ᵀQx_{k+1},
/// i.e. horizon k = 0 is the one-step (greedy) controller. As k grows, K converges to the DARE gain (dare.hpp).
/// Each step is symmetrised, P ← (P + Pᵀ)/2, so rounding cannot make P drift away from symmetry.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

namespace kickdyn {

/// Workspace and result of the recursion. Fixed sizes only: construct once, call computeGain() every cycle.
template <typename Scalar, int StateSize, int InputSize>
class FiniteHorizonLqr {
  static_assert(StateSize > 0 && InputSize > 0, "FiniteHorizonLqr needs fixed, positive sizes");

 public:
  using StateMatrix = Eigen::Matrix<Scalar, StateSize, StateSize>;
  using InputMatrix = Eigen::Matrix<Scalar, StateSize, InputSize>;
  using InputWeight = Eigen::Matrix<Scalar, InputSize, InputSize>;
  using Gain = Eigen::Matrix<Scalar, InputSize, StateSize>;

  /// K for horizon k ≥ 0 (Wenk & Röfer 2014, eqs. (15), (16), corrected). Statuses: InvalidInput (k < 0 or NaN/Inf,
  /// also when the recursion overflows), NotSymmetric (Q or R), NotPositiveSemiDefinite (Q), NotPositiveDefinite
  /// (R, or R + BᵀPB during the recursion; by LDLᵀ/LLᵀ). On failure `gain` is left unchanged.
  template <typename DerivedA, typename DerivedB, typename DerivedQ, typename DerivedR>
  Status computeGain(const Eigen::MatrixBase<DerivedA>& A, const Eigen::MatrixBase<DerivedB>& B,
                     const Eigen::MatrixBase<DerivedQ>& Q, const Eigen::MatrixBase<DerivedR>& R, int horizon,
                     Gain& gain) noexcept {
    const Status inputs = checkWeights(Q, R);
    if (inputs != Status::Ok) {
      return inputs;
    }
    if (horizon < 0 || !A.allFinite() || !B.allFinite()) {
      return Status::InvalidInput;
    }
    return computeGainUnchecked(A, B, Q, R, horizon, gain);
  }

  /// As computeGain() but without the checks of Q and R (for callers that validated them at configuration).
  template <typename DerivedA, typename DerivedB, typename DerivedQ, typename DerivedR>
  Status computeGainUnchecked(const Eigen::MatrixBase<DerivedA>& A, const Eigen::MatrixBase<DerivedB>& B,
                              const Eigen::MatrixBase<DerivedQ>& Q, const Eigen::MatrixBase<DerivedR>& R, int horizon,
                              Gain& gain) noexcept {
    costToGo_ = Q;
    for (int step = 0; step < horizon; ++step) {
      if (!gainFromCostToGo(A, B, R)) {
        return Status::NotPositiveDefinite;
      }
      // P ← Q + AᵀPA − (BᵀPA)ᵀ K with K = (R + BᵀPB)⁻¹ BᵀPA, then symmetrised.
      next_.noalias() = A.transpose() * pA_;
      next_.noalias() -= bPa_.transpose() * gain_;
      costToGo_ = Scalar(0.5) * (next_ + next_.transpose()) + Q;
    }
    if (!gainFromCostToGo(A, B, R)) {
      return Status::NotPositiveDefinite;
    }
    if (!gain_.allFinite()) {
      return Status::InvalidInput;
    }
    gain = gain_;
    return Status::Ok;
  }

  /// P_k of the last successful computeGain().
  const StateMatrix& costToGo() const noexcept { return costToGo_; }

  /// Q symmetric positive semi-definite and R symmetric positive definite, both tested by LDLᵀ pivots.
  template <typename DerivedQ, typename DerivedR>
  static Status checkWeights(const Eigen::MatrixBase<DerivedQ>& Q, const Eigen::MatrixBase<DerivedR>& R) noexcept {
    if (!Q.allFinite() || !R.allFinite()) {
      return Status::InvalidInput;
    }
    const Scalar eps = Eigen::NumTraits<Scalar>::epsilon();
    const Scalar qScale = Q.cwiseAbs().maxCoeff();
    const Scalar rScale = R.cwiseAbs().maxCoeff();
    if ((Q - Q.transpose()).cwiseAbs().maxCoeff() > Scalar(100) * eps * qScale ||
        (R - R.transpose()).cwiseAbs().maxCoeff() > Scalar(100) * eps * rScale) {
      return Status::NotSymmetric;
    }
    const Eigen::LDLT<StateMatrix> qFactor{StateMatrix(Q)};
    if (qFactor.info() != Eigen::Success ||
        qFactor.vectorD().minCoeff() < -Scalar(100) * Scalar(StateSize) * eps * qScale) {
      return Status::NotPositiveSemiDefinite;
    }
    const Eigen::LDLT<InputWeight> rFactor{InputWeight(R)};
    if (rFactor.info() != Eigen::Success ||
        !(rFactor.vectorD().minCoeff() > Scalar(100) * Scalar(InputSize) * eps * rScale)) {
      return Status::NotPositiveDefinite;
    }
    return Status::Ok;
  }

 private:
  template <typename DerivedA, typename DerivedB, typename DerivedR>
  bool gainFromCostToGo(const Eigen::MatrixBase<DerivedA>& A, const Eigen::MatrixBase<DerivedB>& B,
                        const Eigen::MatrixBase<DerivedR>& R) noexcept {
    pA_.noalias() = costToGo_ * A;
    pB_.noalias() = costToGo_ * B;
    bPa_.noalias() = B.transpose() * pA_;
    inputCurvature_ = R;
    inputCurvature_.noalias() += B.transpose() * pB_;
    factor_.compute(inputCurvature_);
    if (factor_.info() != Eigen::Success) {
      return false;
    }
    gain_ = factor_.solve(bPa_);
    return true;
  }

  StateMatrix costToGo_ = StateMatrix::Zero();
  StateMatrix next_ = StateMatrix::Zero();
  StateMatrix pA_ = StateMatrix::Zero();
  InputMatrix pB_ = InputMatrix::Zero();
  Gain bPa_ = Gain::Zero();
  Gain gain_ = Gain::Zero();
  InputWeight inputCurvature_ = InputWeight::Zero();
  Eigen::LLT<InputWeight> factor_{InputSize};
};

}  // namespace kickdyn
