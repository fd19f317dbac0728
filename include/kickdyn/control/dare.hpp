/// @file dare.hpp
/// Stabilising solution of the discrete algebraic Riccati equation by the structure-preserving doubling algorithm.
///
/// Solves X = Aᵀ X A − Aᵀ X B (R + Bᵀ X B)⁻¹ Bᵀ X A + Q for the LQR problem x⁺ = A x + B u, cost Σ xᵀQx + uᵀRu,
/// and gives the gain K = (R + Bᵀ X B)⁻¹ Bᵀ X A of the optimal law u = −K x. Works for fixed-size and dynamic
/// matrices. It is a configuration-time routine (dynamic sizes allocate); it never throws and reports a Status.
/// The iteration runs in at least double precision whatever the Scalar, and the result is rounded to Scalar.
/// Units are those of the caller's model; X has the units of the cost per squared state.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

#include <complex>
#include <type_traits>

namespace kickdyn {

template <typename Scalar>
struct DareOptions {
  int max_iterations = 100;  ///< doubling steps; SDA converges quadratically, stiff problems need ~30
  /// Accepted relative residual ‖Res‖_F / ‖X‖_F of the equation (checked after the iteration).
  double residual_tolerance = 1e-9;
};

/// The stabilising solution and what the solver learnt about it.
template <typename Scalar, int StateSize, int InputSize>
struct DareSolution {
  Eigen::Matrix<Scalar, StateSize, StateSize> X;  ///< symmetric positive semi-definite solution
  Eigen::Matrix<Scalar, InputSize, StateSize> K;  ///< u = −K x
  double relative_residual = 0.0;                 ///< ‖Res‖_F / ‖X‖_F, computed in double
  double closed_loop_spectral_radius = 0.0;       ///< ρ(A − B K) < 1 for a stabilising solution
  int iterations = 0;
};

namespace dare_detail {

template <typename Scalar>
using WorkScalar = std::conditional_t<(sizeof(Scalar) < sizeof(double)), double, Scalar>;


/// Q symmetric to rounding: ‖Q − Qᵀ‖_max ≤ 100 ε ‖Q‖_max.
template <typename Derived>
bool isSymmetric(const Eigen::MatrixBase<Derived>& matrix) {
  using Real = typename Derived::RealScalar;
  const Real scale = matrix.cwiseAbs().maxCoeff();
  return (matrix - matrix.transpose()).cwiseAbs().maxCoeff() <= Real(100) * Eigen::NumTraits<Real>::epsilon() * scale;
}

/// Smallest and largest pivots of the LDLᵀ factorisation, relative to ‖M‖_max (Sylvester's law of inertia: the
/// signs of the pivots are the signs of the eigenvalues).
template <typename Matrix>
void ldltPivotRange(const Matrix& matrix, typename Matrix::RealScalar& smallest, bool& factorised) {
  using Real = typename Matrix::RealScalar;
  const Eigen::LDLT<Matrix> ldlt(matrix);
  factorised = ldlt.info() == Eigen::Success;
  const Real scale = std::max(matrix.cwiseAbs().maxCoeff(), std::numeric_limits<Real>::min());
  smallest = ldlt.vectorD().minCoeff() / scale;
}

template <typename Matrix>
struct NonDeducedMatrix {
  using type = Matrix;
};

/// Popov–Belevitch–Hautus test: rank [A − λI, B] = n for every eigenvalue |λ| ≥ 1 of A (stabilisability);
/// applied to (Aᵀ, Q) it tests detectability of (A, Q^{1/2}) since ker Q = ker Q^{1/2}. Dynamic double matrices, so
/// that the heavy decompositions are instantiated once for every size and scalar.
/// `Matrix` is never deduced (always MatrixXd; arguments convert): being a template parameter, it keeps the
/// eigen-solver out of programs that include this header without solving a DARE.
template <typename Matrix = Eigen::MatrixXd>
bool unstableModesReachable(const typename NonDeducedMatrix<Matrix>::type& A,
                            const typename NonDeducedMatrix<Matrix>::type& B) {
  using Complex = std::complex<double>;
  const Eigen::Index size = A.rows();
  const Eigen::ComplexEigenSolver<Matrix> eigen(A, false);
  if (eigen.info() != Eigen::Success) {
    return false;
  }
  Eigen::MatrixXcd pencil(size, size + B.cols());
  pencil.rightCols(B.cols()) = B.template cast<Complex>();
  const double scale = std::max(A.cwiseAbs().maxCoeff(), B.cwiseAbs().maxCoeff());
  const double margin = 10.0 * std::pow(Eigen::NumTraits<double>::epsilon(), 1.0 / static_cast<double>(size));
  for (Eigen::Index i = 0; i < size; ++i) {
    const Complex lambda = eigen.eigenvalues()(i);
    // A defective eigenvalue on the unit circle comes out perturbed by up to ~ε^(1/size): test those as well.
    if (std::abs(lambda) < 1.0 - margin) {
      continue;
    }
    pencil.leftCols(size) = A.template cast<Complex>();
    pencil.leftCols(size).diagonal().array() -= lambda;
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pencil);
    const double smallest = svd.singularValues()(size - 1);
    if (!(smallest > 1e3 * static_cast<double>(size) * Eigen::NumTraits<double>::epsilon() * scale)) {
      return false;
    }
  }
  return true;
}

/// ρ(M), the largest eigenvalue modulus.
template <typename Matrix = Eigen::MatrixXd>
double spectralRadius(const typename NonDeducedMatrix<Matrix>::type& matrix) {
  return Eigen::ComplexEigenSolver<Matrix>(matrix, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace dare_detail

/// Stabilising solution of the DARE (Chu et al. 2004, structure-preserving doubling algorithm for the DARE).
///
/// Statuses: DimensionMismatch (A not square, B/Q/R not fitting), InvalidInput (NaN/Inf), NotSymmetric (Q or R),
/// NotPositiveSemiDefinite (Q, by LDLᵀ pivots), NotPositiveDefinite (R, by LDLᵀ pivots), NotStabilizable (A, B),
/// NotDetectable (A, Q), NotConverged (no convergence, residual above options.residual_tolerance, or the closed
/// loop A − BK not stable).
template <typename DerivedA, typename DerivedB, typename DerivedQ, typename DerivedR>
Status solveDare(const Eigen::MatrixBase<DerivedA>& A, const Eigen::MatrixBase<DerivedB>& B,
                 const Eigen::MatrixBase<DerivedQ>& Q, const Eigen::MatrixBase<DerivedR>& R,
                 DareSolution<typename DerivedA::Scalar, DerivedA::RowsAtCompileTime, DerivedB::ColsAtCompileTime>&
                     solution,
                 const DareOptions<typename DerivedA::Scalar>& options = {}) {
  using Scalar = typename DerivedA::Scalar;
  using Work = dare_detail::WorkScalar<Scalar>;
  constexpr int n = DerivedA::RowsAtCompileTime;
  constexpr int m = DerivedB::ColsAtCompileTime;
  using MatN = Eigen::Matrix<Work, n, n>;
  using MatNM = Eigen::Matrix<Work, n, m>;
  using MatM = Eigen::Matrix<Work, m, m>;
  using MatMN = Eigen::Matrix<Work, m, n>;

  const Eigen::Index size = A.rows();
  const Eigen::Index inputs = B.cols();
  if (A.cols() != size || B.rows() != size || Q.rows() != size || Q.cols() != size || R.rows() != inputs ||
      R.cols() != inputs || size == 0 || inputs == 0) {
    return Status::DimensionMismatch;
  }
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) {
    return Status::InvalidInput;
  }
  if (!dare_detail::isSymmetric(Q) || !dare_detail::isSymmetric(R)) {
    return Status::NotSymmetric;
  }
  const MatN a = A.template cast<Work>();
  const MatNM b = B.template cast<Work>();
  const MatN q = (Q.template cast<Work>() + Q.transpose().template cast<Work>()) * Work(0.5);
  const MatM r = (R.template cast<Work>() + R.transpose().template cast<Work>()) * Work(0.5);
  const Work pivotTolerance = Work(100) * Work(size) * Eigen::NumTraits<Scalar>::epsilon();
  Work smallestPivot{};
  bool factorised = false;
  dare_detail::ldltPivotRange(q, smallestPivot, factorised);
  if (!factorised || smallestPivot < -pivotTolerance) {
    return Status::NotPositiveSemiDefinite;
  }
  dare_detail::ldltPivotRange(r, smallestPivot, factorised);
  if (!factorised || !(smallestPivot > pivotTolerance)) {
    return Status::NotPositiveDefinite;
  }
  const Eigen::MatrixXd aDouble = a.template cast<double>();
  if (!dare_detail::unstableModesReachable(aDouble, b.template cast<double>())) {
    return Status::NotStabilizable;
  }
  if (!dare_detail::unstableModesReachable(aDouble.transpose(), q.template cast<double>())) {
    return Status::NotDetectable;
  }

  // SDA: A₀ = A, G₀ = B R⁻¹ Bᵀ, H₀ = Q; W = I + G H; A⁺ = A W⁻¹ A, G⁺ = G + A W⁻¹ G Aᵀ, H⁺ = H + Aᵀ H W⁻¹ A.
  // H converges quadratically to X while A → 0.
  MatN doublingA = a;
  MatN doublingG = b * Eigen::LLT<MatM>(r).solve(b.transpose());
  MatN doublingH = q;
  const MatN identity = MatN::Identity(size, size);
  bool converged = false;
  int iteration = 0;
  for (; iteration < options.max_iterations && !converged; ++iteration) {
    const Eigen::PartialPivLU<MatN> lu(identity + doublingG * doublingH);
    const MatN wInvA = lu.solve(doublingA);
    const MatN wInvG = lu.solve(doublingG);
    // H W⁻¹ = H (I + G H)⁻¹ = (I + H G)⁻¹ H (push-through identity).
    const MatN hWInv = Eigen::PartialPivLU<MatN>(identity + doublingH * doublingG).solve(doublingH);
    const MatN nextH = doublingH + doublingA.transpose() * hWInv * doublingA;
    doublingG += doublingA * wInvG * doublingA.transpose();
    doublingA = doublingA * wInvA;
    doublingG = (doublingG + doublingG.transpose()).eval() * Work(0.5);
    const MatN symmetricH = (nextH + nextH.transpose()) * Work(0.5);
    if (!symmetricH.allFinite()) {
      return Status::NotConverged;
    }
    const Work change = (symmetricH - doublingH).norm();
    doublingH = symmetricH;
    converged = change <= Work(10) * Eigen::NumTraits<Work>::epsilon() * doublingH.norm();
  }
  if (!converged) {
    return Status::NotConverged;
  }

  const MatN& x = doublingH;
  const MatM s = r + b.transpose() * x * b;
  const MatMN k = Eigen::LLT<MatM>(s).solve(b.transpose() * x * a);
  const MatN residual = a.transpose() * x * a - x - (b.transpose() * x * a).transpose() * k + q;
  const MatN closedLoop = a - b * k;
  solution.X = x.template cast<Scalar>();
  solution.K = k.template cast<Scalar>();
  solution.iterations = iteration;
  solution.relative_residual =
      static_cast<double>(residual.norm() / std::max(x.norm(), std::numeric_limits<Work>::min()));
  solution.closed_loop_spectral_radius = dare_detail::spectralRadius(closedLoop.template cast<double>());
  if (!(solution.relative_residual <= options.residual_tolerance) || !(solution.closed_loop_spectral_radius < 1.0)) {
    return Status::NotConverged;
  }
  return Status::Ok;
}

}  // namespace kickdyn

// The eigen-solvers of the checks (double whatever the Scalar) compiled once where a program says so: a program that
// links an instance library (kickdyn::precompiled_control, tests' kickdyn_test_control) gets
// KICKDYN_EXTERN_CONTROL_DOUBLE or _FLOAT and compiles neither again (about a minute of g++ -O2 per program).
#if defined(KICKDYN_EXTERN_CONTROL_DOUBLE) || defined(KICKDYN_EXTERN_CONTROL_FLOAT)
namespace kickdyn::dare_detail {
extern template bool unstableModesReachable<Eigen::MatrixXd>(const Eigen::MatrixXd&, const Eigen::MatrixXd&);
extern template double spectralRadius<Eigen::MatrixXd>(const Eigen::MatrixXd&);
}  // namespace kickdyn::dare_detail
#endif
