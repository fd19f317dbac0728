// The control tests' reference solutions, compiled once (kickdyn_test_control) in one unity translation unit with
// the DARE's checks (support/control_instance.cpp first), so Eigen's ComplexEigenSolver<MatrixXd> is compiled once
// for both instead of in test_control as well. no_allocation.hpp first here too, for a build without unity files.
#include "support/no_allocation.hpp"

#include "support/lqr_reference.hpp"

namespace kickdyn::test {

MatrixXd riccatiIterationToConvergence(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                                       int max_steps) {
  MatrixXd P = Q;
  for (int step = 0; step < max_steps; ++step) {
    const MatrixXd K = (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
    MatrixXd next = Q + A.transpose() * P * (A - B * K);
    next = 0.5 * (next + next.transpose()).eval();
    const double change = (next - P).norm();
    P = next;
    if (change <= 1e-15 * P.norm()) {
      break;
    }
  }
  return P;
}

MatrixXd symplecticEigenvectorSolution(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
  const Eigen::Index n = A.rows();
  const MatrixXd G = B * R.llt().solve(B.transpose());
  const MatrixXd AinvT = A.transpose().inverse();
  MatrixXd Z(2 * n, 2 * n);
  Z << A + G * AinvT * Q, -G * AinvT, -AinvT * Q, AinvT;
  const Eigen::ComplexEigenSolver<MatrixXd> eigen(Z);
  Eigen::MatrixXcd stable(2 * n, n);
  Eigen::Index count = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (std::abs(eigen.eigenvalues()(i)) < 1.0 && count < n) {
      stable.col(count++) = eigen.eigenvectors().col(i);
    }
  }
  REQUIRE(count == n);
  const Eigen::MatrixXcd X = stable.bottomRows(n) * stable.topRows(n).inverse();
  return X.real();
}

MatrixXd batchFirstGain(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R, int horizon) {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  const Eigen::Index stages = horizon + 1;
  const MatrixXd qRoot = Q.llt().matrixU();  // Q = qRootᵀ qRoot
  const MatrixXd rRoot = R.llt().matrixU();
  // Residual rows: qRoot·x_t for t = 1..k+1 and rRoot·u_t for t = 0..k; x_t = A^t x0 + Σ_{s<t} A^{t−1−s} B u_s.
  MatrixXd design = MatrixXd::Zero(stages * n + stages * m, stages * m);
  MatrixXd rhs = MatrixXd::Zero(stages * n + stages * m, n);
  MatrixXd power = MatrixXd::Identity(n, n);
  for (Eigen::Index t = 1; t <= stages; ++t) {
    power = A * power;
    rhs.middleRows((t - 1) * n, n) = -qRoot * power;
    MatrixXd inner = B;
    for (Eigen::Index s = t - 1; s >= 0; --s) {
      design.block((t - 1) * n, s * m, n, m) = qRoot * inner;
      inner = A * inner;
    }
  }
  for (Eigen::Index t = 0; t < stages; ++t) {
    design.block(stages * n + t * m, t * m, m, m) = rRoot;
  }
  const MatrixXd inputs = design.colPivHouseholderQr().solve(rhs);  // u = inputs · x0
  return -inputs.topRows(m);
}

double spectralRadius(const MatrixXd& matrix) {
  return Eigen::ComplexEigenSolver<MatrixXd>(matrix, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace kickdyn::test
