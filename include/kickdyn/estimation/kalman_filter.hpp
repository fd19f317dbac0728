/// @file kalman_filter.hpp
/// A fixed-size linear Kalman filter in square-root (Cholesky-factor) covariance form: prediction with F, Q (and
/// optionally B u), measurement update of any fixed size M, both by orthogonal (Householder) triangularisation.
///
/// Invariant: the filter stores x and the lower-triangular factor L of P = L Lᵀ with a positive diagonal, so P is
/// symmetric positive definite by construction after every call that returns Status::Ok; a call that returns
/// anything else leaves x and L bit-identical. Why a factor: L spans the square root of P's dynamic range (P from
/// 1e-12 to 3 gives L from 1e-6 to 1.7), so float keeps about as many significant digits as a dense double filter,
/// where a dense float P with condition 1e12 loses definiteness to rounding. The measurement update produces the
/// factor of the Joseph form (I − K H) P (I − K H)ᵀ + K R Kᵀ (a sum of PSD terms) without forming P. The
/// measurement size M is a template parameter of update(), fixed by the sizes of z, H and R, so one filter takes
/// blocks of different sizes in one cycle (a sequential update of uncorrelated blocks equals the batch update).
/// No allocation: every matrix is fixed-size storage. Units are whatever the caller's model uses.
///
/// Compile time: the arithmetic runs in the detail:: functions below on dynamic-size views (Eigen::Map) of the
/// fixed-size storage, so it is instantiated once per Scalar; a new (N, M) pair adds only the copying glue.
/// Fixed-size Eigen expressions (HouseholderQR, LDLT, products) instantiated per size made a test of a few sizes
/// take many minutes to compile.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/status.hpp"

#include <algorithm>
#include <cmath>

namespace kickdyn {

namespace detail {

template <typename Scalar>
using DynamicMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using MatrixView = Eigen::Map<DynamicMatrix<Scalar>>;
template <typename Scalar>
using ConstMatrixView = Eigen::Map<const DynamicMatrix<Scalar>>;

/// A fixed-size matrix seen as a dynamic-size one (the same memory: fixed-size storage is contiguous and
/// column-major, or a single row or column, whose layout is the same either way).
template <typename Derived>
MatrixView<typename Derived::Scalar> view(Eigen::PlainObjectBase<Derived>& matrix) noexcept {
  static_assert(!Derived::IsRowMajor || Derived::IsVectorAtCompileTime, "column-major storage expected");
  return MatrixView<typename Derived::Scalar>(matrix.data(), matrix.rows(), matrix.cols());
}
template <typename Derived>
ConstMatrixView<typename Derived::Scalar> constView(const Eigen::PlainObjectBase<Derived>& matrix) noexcept {
  static_assert(!Derived::IsRowMajor || Derived::IsVectorAtCompileTime, "column-major storage expected");
  return ConstMatrixView<typename Derived::Scalar>(matrix.data(), matrix.rows(), matrix.cols());
}

/// Overwrites `a` (rows ≥ cols) with the R of a = Q R, Q orthogonal (Householder reflections, Q not formed):
/// upper triangle R, exact zeros below; the signs of R's diagonal are arbitrary. Then Rᵀ R = aᵀ a.
// Kaminski, Bryson & Schmidt 1971 (the triangularisation by Householder reflections both steps rely on)
template <typename Scalar>
void upperTriangularize(MatrixView<Scalar> a) noexcept {
  const Eigen::Index rows = a.rows();
  const Eigen::Index cols = a.cols();
  for (Eigen::Index j = 0; j < cols && j < rows; ++j) {
    auto v = a.col(j).tail(rows - j);
    const Scalar norm = v.norm();
    if (!(norm > Scalar(0))) {
      continue;  // already zero below the diagonal (or not finite: the caller's checks refuse the result)
    }
    // Reflect x onto d e₁ with d = −sign(x₀)‖x‖ (no cancellation); v = x − d e₁, vᵀv = −2 d v₀.
    const Scalar diagonal = v(0) > Scalar(0) ? -norm : norm;
    v(0) -= diagonal;
    const Scalar beta = Scalar(1) / (-diagonal * v(0));  // 2 / vᵀv
    for (Eigen::Index k = j + 1; k < cols; ++k) {
      auto column = a.col(k).tail(rows - j);
      column -= (beta * v.dot(column)) * v;
    }
    v.setZero();
    v(0) = diagonal;
  }
}

/// Overwrites `factor` (n×n) with G, G Gᵀ = A, for the symmetric `a` (n×n, overwritten by the rest A − G Gᵀ)
/// by the outer-product Cholesky factorisation with diagonal pivoting (G is a permuted lower triangle). Rounding
/// is judged per coordinate: a rest with every |rest_ij| ≤ 16 n ε sqrt(A_ii A_jj) counts as zero (A_ii floored at
/// ε max_k A_kk), so the test does not depend on the scales of the coordinates. Returns the rank (columns of G used), or −1 if A is not positive
/// semi-definite (or larger than 64×64).
// Higham 2002, Sect. 10.3 (Cholesky factorisation with pivoting of a semi-definite matrix)
template <typename Scalar>
Eigen::Index psdSquareRoot(MatrixView<Scalar> a, MatrixView<Scalar> factor) noexcept {
  const Eigen::Index n = a.rows();
  constexpr Eigen::Index kMaxSize = 64;
  if (n > kMaxSize) {
    return -1;
  }
  const Scalar relative = Scalar(16) * static_cast<Scalar>(n) * Eigen::NumTraits<Scalar>::epsilon();
  // sqrt(relative · max(|A_ii|, ε max_k |A_kk|)), on the stack: the floor lets a rounding-size negative diagonal
  // (of a computed Q, say) count as zero.
  const Scalar floor = Eigen::NumTraits<Scalar>::epsilon() * a.diagonal().cwiseAbs().maxCoeff();
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxSize, 1> scale(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    scale(i) = std::sqrt(relative * std::max(std::abs(a(i, i)), floor));
    if (a(i, i) < -scale(i) * scale(i)) {
      return -1;
    }
  }
  factor.setZero();
  Eigen::Index rank = 0;
  for (; rank < n; ++rank) {
    Eigen::Index pivot = 0;
    const Scalar largest = (a.diagonal().array() - scale.array().square()).maxCoeff(&pivot);
    if (!(largest > Scalar(0))) {
      break;
    }
    factor.col(rank) = a.col(pivot) / std::sqrt(a(pivot, pivot));
    for (Eigen::Index j = 0; j < n; ++j) {
      a.col(j) -= factor(j, rank) * factor.col(rank);
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if (std::abs(a(i, j)) > scale(i) * scale(j)) {
        return -1;
      }
    }
  }
  return rank;
}

/// A lower-triangular factor is usable when it is finite and its diagonal has no zero (the product is PD).
template <typename Scalar>
bool isUsableFactor(MatrixView<Scalar> factor) noexcept {
  return factor.allFinite() && factor.diagonal().cwiseAbs().minCoeff() > Scalar(0);
}

/// Flips the sign of every column whose diagonal entry is negative (L Lᵀ is unchanged).
template <typename Scalar>
void makeDiagonalPositive(MatrixView<Scalar> factor) noexcept {
  for (Eigen::Index j = 0; j < factor.cols(); ++j) {
    if (factor(j, j) < Scalar(0)) {
      factor.col(j) = -factor.col(j);
    }
  }
}

/// `a` symmetrised into `rest`, then `factor` with factor factorᵀ = a; false if `a` is not PSD (to rounding).
template <typename Scalar>
bool symmetricPsdFactor(ConstMatrixView<Scalar> a, MatrixView<Scalar> rest, MatrixView<Scalar> factor) noexcept {
  rest = Scalar(0.5) * (a + a.transpose());
  return psdSquareRoot<Scalar>(rest, factor) >= 0;
}

/// The lower-triangular L with a positive diagonal and L Lᵀ = P for a symmetric positive definite `p` (full rank
/// to rounding); false otherwise. The pivoted factor G becomes L by triangularising Gᵀ (Lᵀ = Θ Gᵀ). `rest` and
/// `work` are n×n scratch.
template <typename Scalar>
bool lowerFactor(ConstMatrixView<Scalar> p, MatrixView<Scalar> rest, MatrixView<Scalar> work,
                 MatrixView<Scalar> l) noexcept {
  rest = p;
  if (psdSquareRoot<Scalar>(rest, l) != p.rows()) {
    return false;
  }
  work = l.transpose();
  upperTriangularize<Scalar>(work);
  l = work.transpose();
  makeDiagonalPositive<Scalar>(l);
  return isUsableFactor<Scalar>(l);
}

/// x⁺ = F x + input and the lower-triangular L⁺ with L⁺ L⁺ᵀ = F L Lᵀ Fᵀ + G Gᵀ, from [F L, G]ᵀ = Θ [L⁺ᵀ; 0];
/// `work` is (N + P)×N. InvalidInput for non-finite F, G or x⁺, NotPositiveDefinite for a singular L⁺.
// Kaminski, Bryson & Schmidt 1971 (square-root time update by Householder triangularisation)
template <typename Scalar>
Status squareRootPredict(ConstMatrixView<Scalar> f, ConstMatrixView<Scalar> g, ConstMatrixView<Scalar> input,
                         ConstMatrixView<Scalar> x, ConstMatrixView<Scalar> l, MatrixView<Scalar> work,
                         MatrixView<Scalar> x_new, MatrixView<Scalar> l_new) noexcept {
  if (!f.allFinite() || !g.allFinite()) {
    return Status::InvalidInput;
  }
  const Eigen::Index n = l.rows();
  x_new.noalias() = f.lazyProduct(x);
  x_new += input;
  if (!x_new.allFinite()) {
    return Status::InvalidInput;
  }
  work.topRows(n).noalias() = l.transpose().lazyProduct(f.transpose());
  work.bottomRows(g.cols()) = g.transpose();
  upperTriangularize<Scalar>(work);
  l_new = work.topRows(n).transpose();
  makeDiagonalPositive<Scalar>(l_new);
  return isUsableFactor<Scalar>(l_new) ? Status::Ok : Status::NotPositiveDefinite;
}

/// The measurement update in array form: the pre-array [R^½, H L; 0, L] (M + N square, stored transposed in
/// `pre`) is triangularised into [S^½, 0; K S^½, L⁺]; x⁺ = x + (K S^½)(S^½)⁻¹ (z − H x). `r_rest`, `r_factor`
/// are M×M scratch, `innovation` M×1. SensorRejected for non-finite z, an R that is not PSD, a singular S or a
/// singular / non-finite result; InvalidInput for non-finite H or R.
// Kailath, Sayed & Hassibi 2000, Ch. 12 (array form of the measurement update); Bucy & Joseph 1968 (the form of P)
template <typename Scalar>
Status squareRootUpdate(ConstMatrixView<Scalar> z, ConstMatrixView<Scalar> h, ConstMatrixView<Scalar> r,
                        ConstMatrixView<Scalar> x, ConstMatrixView<Scalar> l, MatrixView<Scalar> r_rest,
                        MatrixView<Scalar> r_factor, MatrixView<Scalar> pre, MatrixView<Scalar> innovation,
                        MatrixView<Scalar> x_new, MatrixView<Scalar> l_new) noexcept {
  if (!z.allFinite()) {
    return Status::SensorRejected;
  }
  if (!h.allFinite() || !r.allFinite()) {
    return Status::InvalidInput;
  }
  if (!symmetricPsdFactor<Scalar>(r, r_rest, r_factor)) {
    return Status::SensorRejected;
  }
  const Eigen::Index m = h.rows();
  const Eigen::Index n = h.cols();
  // Transposed pre-array, so that its triangular factor R̃ gives the lower-triangular post-array R̃ᵀ.
  pre.topLeftCorner(m, m) = r_factor.transpose();
  pre.topRightCorner(m, n).setZero();
  pre.bottomLeftCorner(n, m).noalias() = l.transpose().lazyProduct(h.transpose());
  pre.bottomRightCorner(n, n) = l.transpose();
  upperTriangularize<Scalar>(pre);
  const auto s_factor_transposed = pre.topLeftCorner(m, m);  // (S^½)ᵀ, upper triangular
  if (!s_factor_transposed.allFinite() || !(s_factor_transposed.diagonal().cwiseAbs().minCoeff() > Scalar(0))) {
    return Status::SensorRejected;
  }
  auto whitened = innovation.col(0);  // (S^½)⁻¹ (z − H x)
  whitened.noalias() = z.col(0) - h.lazyProduct(x.col(0));
  s_factor_transposed.transpose().template triangularView<Eigen::Lower>().solveInPlace(whitened);
  x_new.noalias() = pre.topRightCorner(m, n).transpose().lazyProduct(whitened);
  x_new += x;
  l_new = pre.bottomRightCorner(n, n).transpose();
  makeDiagonalPositive<Scalar>(l_new);
  if (!x_new.allFinite() || !isUsableFactor<Scalar>(l_new)) {
    return Status::SensorRejected;
  }
  return Status::Ok;
}

}  // namespace detail

template <typename Scalar, int N>
class KalmanFilter {
  static_assert(N > 0, "KalmanFilter needs a fixed, positive state dimension");

 public:
  using State = Eigen::Matrix<Scalar, N, 1>;
  using Covariance = Eigen::Matrix<Scalar, N, N>;
  static constexpr int kStateDimension = N;

  KalmanFilter() noexcept : x_(State::Zero()), l_(Covariance::Identity()) {}

  const State& state() const noexcept { return x_; }
  /// P = L Lᵀ, exactly symmetric (the lower triangle mirrored). Computed on each call (N³ flops).
  Covariance covariance() const noexcept {
    Covariance product;
    detail::view(product).noalias() = detail::constView(l_).lazyProduct(detail::constView(l_).transpose());
    for (Eigen::Index j = 1; j < N; ++j) {
      for (Eigen::Index i = 0; i < j; ++i) {
        product(i, j) = product(j, i);
      }
    }
    return product;
  }
  /// The stored lower-triangular L with P = L Lᵀ and a positive diagonal (zeros above the diagonal).
  const Covariance& covarianceFactor() const noexcept { return l_; }

  /// Sets x and P (factorised by pivoted Cholesky). Refused (InvalidInput, nothing changed) for non-finite values
  /// or a P that is not symmetric positive definite; P is symmetrised before it is factorised.
  template <typename DerivedX, typename DerivedP>
  Status reset(const Eigen::MatrixBase<DerivedX>& x, const Eigen::MatrixBase<DerivedP>& p) noexcept {
    const State x_new = x;
    const Covariance p_plain = p;
    if (!allFinite(x_new) || !allFinite(p_plain)) {
      return Status::InvalidInput;
    }
    Covariance p_new;
    detail::view(p_new) = Scalar(0.5) * (detail::constView(p_plain) + detail::constView(p_plain).transpose());
    Covariance l_new;
    if (!lowerFactor(p_new, l_new)) {
      return Status::InvalidInput;
    }
    x_ = x_new;
    l_ = l_new;
    return Status::Ok;
  }

  /// x ← F x, P ← F P Fᵀ + Q. Refused with InvalidInput for non-finite F or Q, NotPositiveSemiDefinite if Q is not
  /// symmetric positive semi-definite (to rounding), NotPositiveDefinite if the predicted P is singular.
  /// Q is factorised (pivoted Cholesky) on every call; predictWithNoiseFactor() takes a precomputed factor instead.
  // Kaminski, Bryson & Schmidt 1971 (square-root time update by Householder triangularisation)
  template <typename DerivedF, typename DerivedQ>
  Status predict(const Eigen::MatrixBase<DerivedF>& f, const Eigen::MatrixBase<DerivedQ>& q) noexcept {
    Covariance noise_factor;
    const Status status = processNoiseFactor(q, noise_factor);
    return status == Status::Ok ? predictWith(f, noise_factor, State::Zero()) : status;
  }

  /// As predict(F, Q) with the known input: x ← F x + B u.
  // Kaminski, Bryson & Schmidt 1971 (square-root time update); the known input as in Simon 2006, Sect. 5.1
  template <typename DerivedF, typename DerivedQ, typename DerivedB, typename DerivedU>
  Status predict(const Eigen::MatrixBase<DerivedF>& f, const Eigen::MatrixBase<DerivedQ>& q,
                 const Eigen::MatrixBase<DerivedB>& b, const Eigen::MatrixBase<DerivedU>& u) noexcept {
    if (!allFinite(b) || !allFinite(u)) {
      return Status::InvalidInput;
    }
    Covariance noise_factor;
    const Status status = processNoiseFactor(q, noise_factor);
    if (status != Status::Ok) {
      return status;
    }
    const State input = b * u;
    return predictWith(f, noise_factor, input);
  }

  /// x ← F x, P ← F P Fᵀ + G Gᵀ for a process noise given by any factor G (N × P, e.g. diag(σ) or a noise-input
  /// matrix times the noise's Cholesky factor): the cheap form for a constant Q, no factorisation per call.
  /// InvalidInput for non-finite F or G, NotPositiveDefinite if the predicted P is singular.
  // Kaminski, Bryson & Schmidt 1971 (square-root time update by Householder triangularisation)
  template <typename DerivedF, typename DerivedG>
  Status predictWithNoiseFactor(const Eigen::MatrixBase<DerivedF>& f,
                                const Eigen::MatrixBase<DerivedG>& g) noexcept {
    return predictWith(f, g, State::Zero());
  }

  /// Measurement update with z = H x + v, v ~ N(0, R), R symmetric positive semi-definite:
  ///   S = H P Hᵀ + R, K = P Hᵀ S⁻¹, x ← x + K (z − H x), P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ,
  /// computed in array form: the pre-array [R^½, H L; 0, L] is triangularised by Householder reflections into
  /// [S^½, 0; K S^½, L⁺], so L⁺ L⁺ᵀ is the Joseph-form P without P ever being formed.
  /// Refused with SensorRejected (nothing changed) if z is not finite, R is not positive semi-definite, S is
  /// singular or the updated factor is singular or not finite; with InvalidInput if H or R are not finite.
  // Kailath, Sayed & Hassibi 2000, Ch. 12 (array form of the measurement update); Bucy & Joseph 1968 (the form of P)
  template <typename DerivedZ, typename DerivedH, typename DerivedR>
  Status update(const Eigen::MatrixBase<DerivedZ>& z, const Eigen::MatrixBase<DerivedH>& h,
                const Eigen::MatrixBase<DerivedR>& r) noexcept {
    constexpr int M = DerivedZ::RowsAtCompileTime;
    static_assert(M > 0 && DerivedZ::ColsAtCompileTime == 1, "z must be a fixed-size column vector");
    static_assert(DerivedH::RowsAtCompileTime == M && DerivedH::ColsAtCompileTime == N, "H must be M x N");
    static_assert(DerivedR::RowsAtCompileTime == M && DerivedR::ColsAtCompileTime == M, "R must be M x M");
    using MeasurementCovariance = Eigen::Matrix<Scalar, M, M>;
    const Eigen::Matrix<Scalar, M, 1> z_plain = z;
    const Eigen::Matrix<Scalar, M, N> h_plain = h;
    const MeasurementCovariance r_plain = r;
    MeasurementCovariance r_rest;
    MeasurementCovariance r_factor;
    Eigen::Matrix<Scalar, M + N, M + N> pre;
    Eigen::Matrix<Scalar, M, 1> innovation;
    State x_new;
    Covariance l_new;
    const Status status = detail::squareRootUpdate<Scalar>(
        detail::constView(z_plain), detail::constView(h_plain), detail::constView(r_plain), detail::constView(x_),
        detail::constView(l_),
        detail::view(r_rest), detail::view(r_factor), detail::view(pre), detail::view(innovation),
        detail::view(x_new), detail::view(l_new));
    if (status == Status::Ok) {
      x_ = x_new;
      l_ = l_new;
    }
    return status;
  }

  /// True if `matrix` is finite, symmetric and positive definite (full rank to rounding).
  static bool isPositiveDefinite(const Covariance& matrix) noexcept {
    Covariance unused;
    return allFinite(matrix) && matrix == matrix.transpose() && lowerFactor(matrix, unused);
  }

 private:
  static bool lowerFactor(const Covariance& p, Covariance& l) noexcept {
    Covariance rest;
    Covariance work;
    return detail::lowerFactor<Scalar>(detail::constView(p), detail::view(rest), detail::view(work),
                                       detail::view(l));
  }

  template <typename DerivedQ>
  static Status processNoiseFactor(const Eigen::MatrixBase<DerivedQ>& q, Covariance& factor) noexcept {
    static_assert(DerivedQ::RowsAtCompileTime == N && DerivedQ::ColsAtCompileTime == N, "Q must be N x N");
    const Covariance q_plain = q;
    if (!allFinite(q_plain)) {
      return Status::InvalidInput;
    }
    Covariance rest;
    return detail::symmetricPsdFactor<Scalar>(detail::constView(q_plain), detail::view(rest), detail::view(factor))
               ? Status::Ok
               : Status::NotPositiveSemiDefinite;
  }

  template <typename DerivedF, typename DerivedG>
  Status predictWith(const Eigen::MatrixBase<DerivedF>& f, const Eigen::MatrixBase<DerivedG>& g,
                     const State& input) noexcept {
    static_assert(DerivedF::RowsAtCompileTime == N && DerivedF::ColsAtCompileTime == N, "F must be N x N");
    constexpr int P = DerivedG::ColsAtCompileTime;
    static_assert(DerivedG::RowsAtCompileTime == N && P > 0, "G must be N x P, P fixed");
    const Covariance f_plain = f;
    const Eigen::Matrix<Scalar, N, P> g_plain = g;
    Eigen::Matrix<Scalar, N + P, N> work;
    State x_new;
    Covariance l_new;
    const Status status = detail::squareRootPredict<Scalar>(
        detail::constView(f_plain), detail::constView(g_plain), detail::constView(input), detail::constView(x_),
        detail::constView(l_),
        detail::view(work), detail::view(x_new), detail::view(l_new));
    if (status == Status::Ok) {
      x_ = x_new;
      l_ = l_new;
    }
    return status;
  }

  State x_;
  Covariance l_;
};

}  // namespace kickdyn
