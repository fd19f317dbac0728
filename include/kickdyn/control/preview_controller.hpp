/// @file preview_controller.hpp
/// Kajita's cart-table ZMP preview controller: the optimal preview servo with integral action, both axes.
///
/// Per axis the cart-table model (cart_table_model.hpp) with state x = (c, ċ, c̈) and jerk input; the law
///     u(k) = −Gi·Σ_{i≤k} e(i) − Gx·x(k) − Σ_{j=1..N} Gp(j)·p_ref(k+j),   e(i) = p(i) − p_ref(i),
/// minimises Σ Qe·e² + Δxᵀ·Qx·Δx + R·Δu² (Katayama et al. 1985, as used by Kajita et al. 2003). The gains are computed
/// at configuration from the DARE of the augmented system x̃ = (e, Δx), Ã = [[1, CA], [0, A]], B̃ = [CB; B]:
///     Gi = S⁻¹B̃ᵀPĨ,  Gx = S⁻¹B̃ᵀP[CA; A],  Gp(j) = −S⁻¹B̃ᵀ(Ãcᵀ)^{j−1}PĨ,  S = R + B̃ᵀPB̃,  Ãc = Ã − B̃S⁻¹B̃ᵀPÃ,
/// with Ĩ = (1, 0, 0, 0), so Gp(1) = −Gi. The law in this positional form is the sum of Katayama's incremental law
/// from rest at the origin; the physics is translation invariant, which the infinite-horizon gains show as
/// Gx(1) + Σ_{j≥1} Gp(j) = 0. Truncating the sum at N breaks that (NAO numbers, N = 50: the sum is ≈ 1.1e3 1/s³), so
/// a robot at rest on a constant reference p ≠ 0 gets the jerk −(Gx(1) + Σ_{j≤N} Gp(j))·p. By default the references
/// past the window are taken as held at p_ref(k+N) and weighted with the rest of the series, the terminal gain
///     Gt = Σ_{j>N} Gp(j) = −S⁻¹B̃ᵀ(I − Ãcᵀ)⁻¹(Ãcᵀ)^N PĨ,
/// which restores the zero sum (Ãc is Schur stable, so the geometric series converges). Units: any consistent system (SI by default; mm/ms with g = 9.81e-3 gives
/// the same motion when Qe, Qx, R are scaled with the units, see docs/control.md). Positions are in the frame of the
/// ZMP plan (for the kick engine: the support-foot sole frame), x and y are controlled independently with the same
/// gains. The measured-ZMP variant of Wenk & Röfer 2014, Sect. 3.3, puts a measured ZMP (inverse dynamics) in place
/// of the model's ZMP in the error sum. References beyond the end of the plan are held at its last value.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/control/cart_table_model.hpp"
#include "kickdyn/control/dare.hpp"
#include "kickdyn/status.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

namespace kickdyn {

/// Configuration of the preview controller. Defaults: the NAO's 10 ms cycle and 0.2 m COM height, Kajita's weights.
template <typename Scalar>
struct PreviewParameters {
  Scalar dt = Scalar(0.01);          ///< control period Δt [s]
  Scalar com_height = Scalar(0.2);   ///< z_c [m]
  Scalar gravity = Scalar(9.81);     ///< g [m/s²]
  Scalar qe = Scalar(1);             ///< weight of the ZMP error e² [1/m²]
  Eigen::Matrix<Scalar, 3, 3> qx = Eigen::Matrix<Scalar, 3, 3>::Zero();  ///< weight of Δx = (Δc, Δċ, Δc̈), PSD
  Scalar r = Scalar(1e-6);           ///< weight of the jerk increment Δu² [s⁶/m²]
  int preview_steps = 50;            ///< N ≥ 1 future references p_ref(k+1..k+N)
  /// Weight p_ref(k+N) also with the terminal gain Gt (the references past the window held there): a constant
  /// reference then needs no jerk wherever it lies. false: the textbook truncated law (Kajita et al. 2003).
  bool hold_reference_beyond_preview = true;
};

/// The preview servo's gains. gp(0) is Gp(1) of the law, gp(N−1) is Gp(N).
template <typename Scalar>
struct PreviewGains {
  Scalar gi = Scalar(0);                                ///< Gi, on the ZMP error sum [1/s³]
  Eigen::Matrix<Scalar, 1, 3> gx = Eigen::Matrix<Scalar, 1, 3>::Zero();  ///< Gx, on (c, ċ, c̈)
  Eigen::Matrix<Scalar, 1, Eigen::Dynamic> gp;          ///< Gp(1..N), on p_ref(k+1..k+N) [1/s³]
  Scalar gt = Scalar(0);  ///< Gt = Σ_{j>N} Gp(j), also on p_ref(k+N); 0 unless hold_reference_beyond_preview [1/s³]
};

/// Empty when the parameters are usable, otherwise a message naming the first bad value.
template <typename Scalar>
std::string describeInvalidPreviewParameters(const PreviewParameters<Scalar>& parameters) {
  std::string problem = CartTableModel<Scalar>::describeInvalid(parameters.dt, parameters.com_height,
                                                                parameters.gravity);
  std::ostringstream message;
  if (!problem.empty()) {
    return problem;
  }
  if (!(isFinite(parameters.qe) && parameters.qe > Scalar(0))) {
    message << "qe = " << parameters.qe << " must be finite and positive";
  } else if (!(isFinite(parameters.r) && parameters.r > Scalar(0))) {
    message << "r = " << parameters.r << " must be finite and positive";
  } else if (!parameters.qx.allFinite()) {
    message << "qx must be finite";
  } else if (parameters.preview_steps < 1) {
    message << "preview_steps (N) = " << parameters.preview_steps << " must be at least 1";
  }
  return message.str();
}

/// Gi, Gx, Gp(1..N) from the DARE of the augmented system (Katayama et al. 1985; Kajita et al. 2003), computed in
/// at least double precision. Statuses: InvalidInput (see describeInvalidPreviewParameters), the statuses of
/// solveDare() (e.g. NotSymmetric or NotPositiveSemiDefinite for a bad qx).
template <typename Scalar>
Status computePreviewGains(const PreviewParameters<Scalar>& parameters, PreviewGains<Scalar>& gains) {
  if (!describeInvalidPreviewParameters(parameters).empty()) {
    return Status::InvalidInput;
  }
  using Work = dare_detail::WorkScalar<Scalar>;
  const CartTableModel<Work> model(Work(parameters.dt), Work(parameters.com_height), Work(parameters.gravity));
  Eigen::Matrix<Work, 4, 4> augmentedA = Eigen::Matrix<Work, 4, 4>::Zero();
  Eigen::Matrix<Work, 4, 1> augmentedB;
  augmentedA(0, 0) = Work(1);
  augmentedA.template block<1, 3>(0, 1) = model.C() * model.A();
  augmentedA.template block<3, 3>(1, 1) = model.A();
  augmentedB(0) = model.C() * model.B();
  augmentedB.template tail<3>() = model.B();
  Eigen::Matrix<Work, 4, 4> weights = Eigen::Matrix<Work, 4, 4>::Zero();
  weights(0, 0) = Work(parameters.qe);
  weights.template block<3, 3>(1, 1) = parameters.qx.template cast<Work>();
  const Eigen::Matrix<Work, 1, 1> inputWeight = Eigen::Matrix<Work, 1, 1>::Constant(Work(parameters.r));

  DareSolution<Work, 4, 1> dare;
  const Status status = solveDare(augmentedA, augmentedB, weights, inputWeight, dare);
  if (status != Status::Ok) {
    return status;
  }
  // dare.K = S⁻¹B̃ᵀPÃ = [Gi, Gx] because Ã's first column is Ĩ and its others are [CA; A].
  const Work inverseCurvature = Work(1) / (Work(parameters.r) + augmentedB.dot(dare.X * augmentedB));
  const Eigen::Matrix<Work, 4, 4> closedLoopTransposed = (augmentedA - augmentedB * dare.K).transpose();
  Eigen::Matrix<Work, 4, 1> previewDirection = dare.X.col(0);  // (Ãcᵀ)^{j−1} P Ĩ, starting at j = 1
  gains.gi = Scalar(dare.K(0));
  gains.gx = dare.K.template tail<3>().template cast<Scalar>();
  gains.gp.resize(parameters.preview_steps);
  for (int j = 0; j < parameters.preview_steps; ++j) {
    gains.gp(j) = Scalar(-inverseCurvature * augmentedB.dot(previewDirection));
    previewDirection = closedLoopTransposed * previewDirection;
  }
  // previewDirection = (Ãcᵀ)^N PĨ now; Σ_{j>N} (Ãcᵀ)^{j−1} PĨ = (I − Ãcᵀ)⁻¹ (Ãcᵀ)^N PĨ.
  gains.gt = Scalar(0);
  if (parameters.hold_reference_beyond_preview) {
    const Eigen::Matrix<Work, 4, 1> tail =
        (Eigen::Matrix<Work, 4, 4>::Identity() - closedLoopTransposed).partialPivLu().solve(previewDirection);
    gains.gt = Scalar(-inverseCurvature * augmentedB.dot(tail));
  }
  return Status::Ok;
}

/// What one update() computed, all at the cycle's time k (before the state advances to k+1). Both axes: row 0 = x.
template <typename Scalar>
struct PreviewStep {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  Vector2 reference = Vector2::Zero();         ///< p_ref(k) [m]
  Vector2 model_zmp = Vector2::Zero();         ///< C x(k), the cart-table ZMP [m]
  Vector2 tracked_zmp = Vector2::Zero();       ///< the ZMP in the error sum: model_zmp or the measured one [m]
  Vector2 com = Vector2::Zero();               ///< c(k) [m]
  Vector2 com_velocity = Vector2::Zero();      ///< ċ(k) [m/s]
  Vector2 com_acceleration = Vector2::Zero();  ///< c̈(k) [m/s²]
  Vector2 jerk = Vector2::Zero();              ///< u(k), applied over [k, k+1) [m/s³]
};

/// The controller: gains fixed at construction, per-cycle update() O(N), noexcept and allocation-free.
template <typename Scalar>
class PreviewController {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using ZmpPlan = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;
  /// Column i = p_ref at cycle i [m]; pass a Matrix<Scalar, 2, Dynamic> (or a block of its columns) to avoid copies.
  using ZmpPlanRef = Eigen::Ref<const ZmpPlan>;

  /// Throws std::invalid_argument naming the bad value, or the DARE status when no stabilising solution exists.
  explicit PreviewController(const PreviewParameters<Scalar>& parameters)
      : parameters_(parameters),
        model_(checked(parameters).dt, parameters.com_height, parameters.gravity) {
    const Status status = computePreviewGains(parameters, gains_);
    if (status != Status::Ok) {
      throw std::invalid_argument("PreviewController: no stabilising DARE solution (" +
                                  std::string(statusName(status)) + ")");
    }
    // tailSum_(m) = Σ_{j>m} Gp(j) + Gt: the part of the preview sum whose references lie past the plan's end.
    const Eigen::Index n = gains_.gp.size();
    tailSum_.setZero(n + 1);
    tailSum_(n) = gains_.gt;
    for (Eigen::Index m = n - 1; m >= 0; --m) {
      tailSum_(m) = tailSum_(m + 1) + gains_.gp(m);
    }
    reset(Vector2::Zero());
  }

  /// At rest at `com` (ċ = c̈ = 0) with an empty error sum.
  void reset(const Vector2& com) noexcept {
    state_.setZero();
    state_.row(0) = com.transpose();
    errorSum_.setZero();
  }

  /// One cycle with the model's ZMP in the error sum. `now` indexes the plan column of this cycle. Statuses:
  /// DimensionMismatch (empty plan), InvalidInput (now < 0, NaN in the used part of the plan); then nothing changes.
  Status update(const ZmpPlanRef& plan, Eigen::Index now, PreviewStep<Scalar>& step) noexcept {
    return advance(plan, now, model_.C() * state_, step);
  }

  /// One cycle of the measured-ZMP variant (Wenk & Röfer 2014, Sect. 3.3): `measured_zmp` [m], e.g. from inverse
  /// dynamics, replaces the model's ZMP in e(k). Statuses as update(), InvalidInput for a NaN measurement.
  Status update(const ZmpPlanRef& plan, Eigen::Index now, const Vector2& measured_zmp,
                PreviewStep<Scalar>& step) noexcept {
    return advance(plan, now, measured_zmp.transpose(), step);
  }

  const PreviewGains<Scalar>& gains() const noexcept { return gains_; }
  const PreviewParameters<Scalar>& parameters() const noexcept { return parameters_; }
  const CartTableModel<Scalar>& model() const noexcept { return model_; }
  /// Column 0 = x axis, column 1 = y axis; rows c, ċ, c̈ of the next cycle after update().
  const Eigen::Matrix<Scalar, 3, 2>& state() const noexcept { return state_; }
  Vector2 com() const noexcept { return state_.row(0).transpose(); }
  const Vector2& errorSum() const noexcept { return errorSum_; }

 private:
  static const PreviewParameters<Scalar>& checked(const PreviewParameters<Scalar>& parameters) {
    const std::string problem = describeInvalidPreviewParameters(parameters);
    if (!problem.empty()) {
      throw std::invalid_argument("PreviewController: " + problem);
    }
    return parameters;
  }

  template <typename ZmpRow>
  Status advance(const ZmpPlanRef& plan, Eigen::Index now, const ZmpRow& tracked, PreviewStep<Scalar>& step) noexcept {
    const Eigen::Index length = plan.cols();
    if (length == 0) {
      return Status::DimensionMismatch;
    }
    if (now < 0 || !tracked.allFinite()) {
      return Status::InvalidInput;
    }
    const Eigen::Index last = length - 1;
    const Eigen::Index current = now < last ? now : last;
    const Eigen::Index previewCount = gains_.gp.size();
    const Eigen::Index inPlan = std::min(previewCount, last - current);  // references k+1.. that the plan holds
    const auto window = plan.middleCols(current, inPlan + 1);
    if (!window.allFinite()) {
      return Status::InvalidInput;
    }
    step.reference = plan.col(current);
    step.model_zmp = (model_.C() * state_).transpose();
    step.tracked_zmp = tracked.transpose();
    step.com = state_.row(0).transpose();
    step.com_velocity = state_.row(1).transpose();
    step.com_acceleration = state_.row(2).transpose();

    errorSum_ += step.tracked_zmp - step.reference;
    // Kajita et al. 2003 (Katayama et al. 1985): u = −Gi Σe − Gx x − Σ_j Gp(j) p_ref(k+j) − Gt p_ref(k+N), the
    // references past the plan's end held at its last value.
    Vector2 preview = window.rightCols(inPlan) * gains_.gp.head(inPlan).transpose();
    if (inPlan < previewCount) {
      preview += plan.col(last) * tailSum_(inPlan);
    } else {
      preview += window.col(inPlan) * gains_.gt;
    }
    step.jerk = -gains_.gi * errorSum_ - (gains_.gx * state_).transpose() - preview;
    state_ = model_.A() * state_ + model_.B() * step.jerk.transpose();
    return Status::Ok;
  }

  PreviewParameters<Scalar> parameters_;
  CartTableModel<Scalar> model_;
  PreviewGains<Scalar> gains_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> tailSum_;
  Eigen::Matrix<Scalar, 3, 2> state_ = Eigen::Matrix<Scalar, 3, 2>::Zero();
  Vector2 errorSum_ = Vector2::Zero();
};

}  // namespace kickdyn

// The gains' DARE compiled once where a program says so (as dare.hpp's checks; kick_engine.hpp does the same for the
// engine): with KICKDYN_EXTERN_CONTROL_DOUBLE or _FLOAT a program takes computePreviewGains() from the instance
// library it links (src/precompiled_control.cpp, tests/support/control_instance.cpp).
#ifdef KICKDYN_EXTERN_CONTROL_DOUBLE
namespace kickdyn {
extern template Status computePreviewGains<double>(const PreviewParameters<double>&, PreviewGains<double>&);
}  // namespace kickdyn
#endif
#ifdef KICKDYN_EXTERN_CONTROL_FLOAT
namespace kickdyn {
extern template Status computePreviewGains<float>(const PreviewParameters<float>&, PreviewGains<float>&);
}  // namespace kickdyn
#endif
