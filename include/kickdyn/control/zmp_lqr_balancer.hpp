/// @file zmp_lqr_balancer.hpp
/// The ZMP balancer of Wenk & Röfer 2014, Sect. 3.2: a finite-horizon LQR on the ZMP linearised in two joint pairs of
/// the support leg, rebuilt every cycle from the current ZMP derivatives.
///
/// Joint pairs: pitch = hip pitch + ankle pitch, roll = hip roll + ankle roll, coupled by β: a pair change Δθ′ moves
/// the hip by Δθ′ and the ankle by β·Δθ′. State x = [e_x, e_y, θ̇′_roll, θ̈′_roll, θ̇′_pitch, θ̈′_pitch] with the ZMP
/// error e = p − p_d [m] in the support-foot sole frame, pair rates [rad/s, rad/s²]; input u = (θ⃛′_roll, θ⃛′_pitch)
/// [rad/s³], held over one cycle ΔT [s]. The pair motion (θ′, θ̇′, θ̈′) is the balancer's own offset added to the
/// commanded joint angles; the remaining support-leg joints are not changed.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/control/support_leg_zmp_derivatives.hpp"
#include "kickdyn/status.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace kickdyn {

/// Configuration. The defaults give a stable closed loop on the NAO (docs/control.md, tests/test_zmp_lqr_balancer.cpp).
template <typename Scalar>
struct ZmpLqrBalancerParameters {
  Scalar dt = Scalar(0.01);             ///< ΔT, the motion cycle [s]
  Scalar roll_coupling = Scalar(-1);    ///< β of the roll pair (−1 keeps the torso's roll)
  Scalar pitch_coupling = Scalar(-1);   ///< β of the pitch pair (−1 keeps the torso's pitch)
  Scalar error_weight = Scalar(1e4);    ///< Q of e_x, e_y [1/m²]
  Scalar velocity_weight = Scalar(10);  ///< Q of θ̇′ [s²/rad²]
  Scalar acceleration_weight = Scalar(0.1);  ///< Q of θ̈′ [s⁴/rad²]
  Scalar jerk_weight = Scalar(1e-6);    ///< R of θ⃛′ [s⁶/rad²]
  int horizon = 100;                    ///< k of eq. (16): the gain is the first of a (k+1)-stage problem
};

/// The result of one cycle.
template <typename Scalar>
struct ZmpLqrBalancerStep {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  Vector2 jerk = Vector2::Zero();            ///< u_t = (θ⃛′_roll, θ⃛′_pitch) [rad/s³]
  Vector2 pair_angle = Vector2::Zero();      ///< θ′_{t+1} (roll, pitch) [rad]
  Scalar hip_pitch_offset = Scalar(0);       ///< θ′_pitch, to add to the commanded hip pitch [rad]
  Scalar ankle_pitch_offset = Scalar(0);     ///< β_pitch·θ′_pitch [rad]
  Scalar hip_roll_offset = Scalar(0);        ///< θ′_roll [rad]
  Scalar ankle_roll_offset = Scalar(0);      ///< β_roll·θ′_roll [rad]
  Eigen::Matrix<Scalar, 2, 6> gain = Eigen::Matrix<Scalar, 2, 6>::Zero();  ///< K of u_t = −K x_t
};

template <typename Scalar>
class ZmpLqrBalancer {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using StateVector = Eigen::Matrix<Scalar, 6, 1>;
  using StateMatrix = Eigen::Matrix<Scalar, 6, 6>;
  using InputMatrix = Eigen::Matrix<Scalar, 6, 2>;

  /// Throws std::invalid_argument naming the bad value.
  explicit ZmpLqrBalancer(const ZmpLqrBalancerParameters<Scalar>& parameters);

  /// Empty when the parameters are usable, otherwise a message naming the first bad one.
  static std::string describeInvalid(const ZmpLqrBalancerParameters<Scalar>& p);

  /// The linear model x_{t+1} = A x_t + B u_t (Wenk & Röfer 2014, eqs. (11)–(14), corrected). With the paired
  /// derivatives ∂p/∂φ′ = ∂p/∂φ_hip + β·∂p/∂φ_ankle (eq. (11)), per pair a₁ = ∂p/∂θ′·ΔT, a₂ = ∂p/∂θ′·ΔT²/2 +
  /// ∂p/∂θ̇′·ΔT, b₁ = ∂p/∂θ′·ΔT³/6 + ∂p/∂θ̇′·ΔT²/2 + ∂p/∂θ̈′·ΔT; A = [[I, a₁ʳ, a₂ʳ, a₁ᵖ, a₂ᵖ], [0, J, 0], [0, 0, J]]
  /// with J = [[1, ΔT], [0, 1]], B = [[b₁ʳ, b₁ᵖ], [ΔT²/2, 0], [ΔT, 0], [0, ΔT²/2], [0, ΔT]].
  static void buildLinearModel(const SupportLegZmpDerivatives<Scalar>& d,
                               const ZmpLqrBalancerParameters<Scalar>& p, StateMatrix& A, InputMatrix& B) noexcept;

  /// Pair motion back to rest at zero offset.
  void reset() noexcept {
    angle_.setZero();
    velocity_.setZero();
    acceleration_.setZero();
  }

  /// One cycle: rebuild the model from `derivatives`, u_t = −K x_t (eq. (15)) with K from P_k (eq. (16)), then advance
  /// the pair motion with the jerk, θ′_{t+1} = θ′ + ΔTθ̇′ + ΔT²θ̈′/2 + ΔT³θ⃛′/6 (Wenk & Röfer 2014, Sect. 3.2).
  /// `zmp` is the current ZMP (e.g. from inverse dynamics), `zmp_demanded` p_d [m]. Statuses: InvalidInput (NaN/Inf
  /// input or a gain that overflowed), NotPositiveDefinite (recursion broke down); then the pair motion (θ′, θ̇′, θ̈′)
  /// and `step` are left unchanged (only A() and B() show the rejected cycle's linear model).
  Status update(const SupportLegZmpDerivatives<Scalar>& derivatives, const Vector2& zmp, const Vector2& zmp_demanded,
                ZmpLqrBalancerStep<Scalar>& step) noexcept;

  const ZmpLqrBalancerParameters<Scalar>& parameters() const noexcept { return parameters_; }
  /// The model of the last update() (or of zero derivatives before the first).
  const StateMatrix& A() const noexcept { return A_; }
  const InputMatrix& B() const noexcept { return B_; }
  const StateMatrix& Q() const noexcept { return Q_; }
  const Eigen::Matrix<Scalar, 2, 2>& R() const noexcept { return R_; }
  /// Pair motion (roll, pitch): θ′ [rad], θ̇′ [rad/s], θ̈′ [rad/s²].
  const Vector2& pairAngle() const noexcept { return angle_; }
  const Vector2& pairVelocity() const noexcept { return velocity_; }
  const Vector2& pairAcceleration() const noexcept { return acceleration_; }

 private:
  using ErrorBlock = Eigen::Matrix<Scalar, 2, 4>;
  using PairBlock = Eigen::Matrix<Scalar, 4, 4>;

  // Products with the constant parts of the model: D = diag(J, J), J = [[1, ΔT], [0, 1]], and Bs = diag(b, b),
  // b = (ΔT²/2, ΔT), the pair-rate rows of A and B.
  template <typename Derived>
  Eigen::Matrix<Scalar, Derived::RowsAtCompileTime, 4> timesD(const Eigen::MatrixBase<Derived>& x) const noexcept {
    Eigen::Matrix<Scalar, Derived::RowsAtCompileTime, 4> y = x;
    y.col(1) += parameters_.dt * x.col(0);
    y.col(3) += parameters_.dt * x.col(2);
    return y;
  }
  template <typename Derived>
  Eigen::Matrix<Scalar, Derived::RowsAtCompileTime, 2> timesBs(const Eigen::MatrixBase<Derived>& x) const noexcept {
    Eigen::Matrix<Scalar, Derived::RowsAtCompileTime, 2> y;
    y.col(0) = b0_ * x.col(0) + b1_ * x.col(1);
    y.col(1) = b0_ * x.col(2) + b1_ * x.col(3);
    return y;
  }

  /// K from P_k by eqs. (15), (16) (the recursion of FiniteHorizonLqr, same convention), written out for
  /// A = [[I, M], [0, D]], B = [[Be], [Bs]] with only M and Be changing from cycle to cycle.
  bool structuredGain(Eigen::Matrix<Scalar, 2, 6>& gain) noexcept;

  ZmpLqrBalancerParameters<Scalar> parameters_;
  StateMatrix Q_;
  Eigen::Matrix<Scalar, 2, 2> R_;
  StateMatrix A_;
  InputMatrix B_;
  StateMatrix costToGo_;
  Scalar b0_;
  Scalar b1_;
  Vector2 angle_ = Vector2::Zero();
  Vector2 velocity_ = Vector2::Zero();
  Vector2 acceleration_ = Vector2::Zero();
};

// The members above that a cycle or a construction runs, defined after the class so that an explicit instantiation
// declaration (below) keeps them out of a program that takes them from an instance library.

template <typename Scalar>
ZmpLqrBalancer<Scalar>::ZmpLqrBalancer(const ZmpLqrBalancerParameters<Scalar>& parameters) : parameters_(parameters) {
  const std::string problem = describeInvalid(parameters);
  if (!problem.empty()) {
    throw std::invalid_argument("ZmpLqrBalancer: " + problem);
  }
  Q_.setZero();
  Q_.diagonal() << parameters.error_weight, parameters.error_weight, parameters.velocity_weight,
      parameters.acceleration_weight, parameters.velocity_weight, parameters.acceleration_weight;
  R_ = Eigen::Matrix<Scalar, 2, 2>::Identity() * parameters.jerk_weight;
  b0_ = parameters.dt * parameters.dt / Scalar(2);
  b1_ = parameters.dt;
  buildLinearModel(SupportLegZmpDerivatives<Scalar>{}, parameters, A_, B_);
}

template <typename Scalar>
std::string ZmpLqrBalancer<Scalar>::describeInvalid(const ZmpLqrBalancerParameters<Scalar>& p) {
  std::ostringstream message;
  const auto positive = [](Scalar value) { return isFinite(value) && value > Scalar(0); };
  if (!positive(p.dt)) {
    message << "dt = " << p.dt << " must be finite and positive";
  } else if (!isFinite(p.roll_coupling) || !isFinite(p.pitch_coupling)) {
    message << "couplings (beta) must be finite";
  } else if (!positive(p.error_weight)) {
    message << "error_weight = " << p.error_weight << " must be finite and positive";
  } else if (!(isFinite(p.velocity_weight) && p.velocity_weight >= Scalar(0))) {
    message << "velocity_weight = " << p.velocity_weight << " must be finite and non-negative";
  } else if (!(isFinite(p.acceleration_weight) && p.acceleration_weight >= Scalar(0))) {
    message << "acceleration_weight = " << p.acceleration_weight << " must be finite and non-negative";
  } else if (!positive(p.jerk_weight)) {
    message << "jerk_weight = " << p.jerk_weight << " must be finite and positive";
  } else if (p.horizon < 0) {
    message << "horizon = " << p.horizon << " must be non-negative";
  }
  return message.str();
}

template <typename Scalar>
void ZmpLqrBalancer<Scalar>::buildLinearModel(const SupportLegZmpDerivatives<Scalar>& d,
                                              const ZmpLqrBalancerParameters<Scalar>& p, StateMatrix& A,
                                              InputMatrix& B) noexcept {
  const Scalar dt = p.dt;
  const Scalar dt2 = dt * dt / Scalar(2);
  const Scalar dt3 = dt * dt * dt / Scalar(6);
  A.setIdentity();
  B.setZero();
  for (int pair = 0; pair < 2; ++pair) {
    const auto& hip = pair == 0 ? d.hip_roll : d.hip_pitch;
    const auto& ankle = pair == 0 ? d.ankle_roll : d.ankle_pitch;
    const Scalar beta = pair == 0 ? p.roll_coupling : p.pitch_coupling;
    const Eigen::Matrix<Scalar, 2, 3> paired = hip + beta * ankle;  // Wenk & Röfer 2014, eq. (11)
    A.template block<2, 1>(0, 2 + 2 * pair) = paired.col(0) * dt;
    A.template block<2, 1>(0, 3 + 2 * pair) = paired.col(0) * dt2 + paired.col(1) * dt;
    B.template block<2, 1>(0, pair) = paired.col(0) * dt3 + paired.col(1) * dt2 + paired.col(2) * dt;
    A(2 + 2 * pair, 3 + 2 * pair) = dt;
    B(2 + 2 * pair, pair) = dt2;
    B(3 + 2 * pair, pair) = dt;
  }
}

template <typename Scalar>
Status ZmpLqrBalancer<Scalar>::update(const SupportLegZmpDerivatives<Scalar>& derivatives, const Vector2& zmp,
                                      const Vector2& zmp_demanded, ZmpLqrBalancerStep<Scalar>& step) noexcept {
  if (!zmp.allFinite() || !zmp_demanded.allFinite() || !derivatives.hip_pitch.allFinite() ||
      !derivatives.ankle_pitch.allFinite() || !derivatives.hip_roll.allFinite() ||
      !derivatives.ankle_roll.allFinite()) {
    return Status::InvalidInput;
  }
  buildLinearModel(derivatives, parameters_, A_, B_);
  Eigen::Matrix<Scalar, 2, 6> gain;
  if (!structuredGain(gain)) {
    return Status::NotPositiveDefinite;
  }
  if (!gain.allFinite()) {
    return Status::InvalidInput;
  }
  step.gain = gain;
  StateVector x;
  x << zmp - zmp_demanded, velocity_(0), acceleration_(0), velocity_(1), acceleration_(1);
  step.jerk.noalias() = -step.gain * x;
  const Scalar dt = parameters_.dt;
  angle_ += dt * velocity_ + (dt * dt / Scalar(2)) * acceleration_ + (dt * dt * dt / Scalar(6)) * step.jerk;
  velocity_ += dt * acceleration_ + (dt * dt / Scalar(2)) * step.jerk;
  acceleration_ += dt * step.jerk;
  step.pair_angle = angle_;
  step.hip_roll_offset = angle_(0);
  step.ankle_roll_offset = parameters_.roll_coupling * angle_(0);
  step.hip_pitch_offset = angle_(1);
  step.ankle_pitch_offset = parameters_.pitch_coupling * angle_(1);
  return Status::Ok;
}

template <typename Scalar>
bool ZmpLqrBalancer<Scalar>::structuredGain(Eigen::Matrix<Scalar, 2, 6>& gain) noexcept {
  const ErrorBlock M = A_.template block<2, 4>(0, 2);
  const Eigen::Matrix<Scalar, 2, 2> Be = B_.template topRows<2>();
  StateMatrix& P = costToGo_;
  P = Q_;
  Eigen::Matrix<Scalar, 2, 6> L;  // BᵀPA
  for (int step = 0;; ++step) {
    const Eigen::Matrix<Scalar, 2, 2> Pee = P.template topLeftCorner<2, 2>();
    const ErrorBlock Pes = P.template topRightCorner<2, 4>();
    const PairBlock Pss = P.template bottomRightCorner<4, 4>();
    // PB = [Ve; Vs], S = R + BᵀPB, BᵀPA = [Veᵀ, VeᵀM + VsᵀD].
    Eigen::Matrix<Scalar, 2, 2> Ve = Pee * Be;
    Ve += timesBs(Pes);
    Eigen::Matrix<Scalar, 4, 2> Vs = Pes.transpose() * Be;
    Vs += timesBs(Pss);
    Eigen::Matrix<Scalar, 2, 2> S = R_ + Be.transpose() * Ve;
    S.row(0) += b0_ * Vs.row(0) + b1_ * Vs.row(1);
    S.row(1) += b0_ * Vs.row(2) + b1_ * Vs.row(3);
    L.template leftCols<2>() = Ve.transpose();
    L.template rightCols<4>() = Ve.transpose() * M + timesD(Vs.transpose());
    const Scalar det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
    if (!(S(0, 0) > Scalar(0) && det > Scalar(0))) {
      return false;
    }
    Eigen::Matrix<Scalar, 2, 2> inverse;
    inverse << S(1, 1), -S(0, 1), -S(1, 0), S(0, 0);
    gain.noalias() = (inverse / det) * L;
    if (step == parameters_.horizon) {
      return true;
    }
    // AᵀPA = [[Pee, T], [Tᵀ, MᵀT + DᵀU]] with T = PeeM + PesD, U = PesᵀM + PssD.
    ErrorBlock T = Pee * M;
    T += timesD(Pes);
    PairBlock U = Pes.transpose() * M;
    U += timesD(Pss);
    PairBlock lower = M.transpose() * T;
    lower += timesD(U.transpose()).transpose();
    P.template topLeftCorner<2, 2>() = Pee;
    P.template topRightCorner<2, 4>() = T;
    P.template bottomLeftCorner<4, 2>() = T.transpose();
    P.template bottomRightCorner<4, 4>() = lower;
    P.noalias() -= L.transpose() * gain;
    P = Scalar(0.5) * (P + P.transpose()).eval() + Q_;
  }
}

}  // namespace kickdyn

// Compiled once where a program says so (as kick_engine.hpp does for the engine): with KICKDYN_EXTERN_CORE_DOUBLE or
// _FLOAT a program takes these members from the instance library it links (src/precompiled_core.cpp,
// tests/support/core_instance.cpp; docs/benchmarks.md, "Build and CI time").
#ifdef KICKDYN_EXTERN_CORE_DOUBLE
namespace kickdyn {
extern template class ZmpLqrBalancer<double>;
}  // namespace kickdyn
#endif
#ifdef KICKDYN_EXTERN_CORE_FLOAT
namespace kickdyn {
extern template class ZmpLqrBalancer<float>;
}  // namespace kickdyn
#endif
