/// @file lqr_reference.hpp
/// Independent reference solutions for the control tests, written the slow and obvious way in double:
/// Riccati iteration to convergence, the stable invariant subspace of the symplectic matrix, the batch least-squares
/// solution of a finite-horizon LQR problem, and the cart-table preview model built from its definition.
#pragma once

#include <catch2/catch.hpp>

#include "kickdyn/config.hpp"

#include <random>

namespace kickdyn::test {

using MatrixXd = Eigen::MatrixXd;

/// The discrete Riccati map iterated from P = Q until it stops changing (rate ρ(A − BK)² per step).
MatrixXd riccatiIterationToConvergence(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                                       int max_steps = 2000000);

/// X = U₂U₁⁻¹ from the eigenvectors of the symplectic matrix [[A + G A⁻ᵀQ, −G A⁻ᵀ], [−A⁻ᵀQ, A⁻ᵀ]], G = B R⁻¹ Bᵀ,
/// that belong to its eigenvalues inside the unit circle (needs A invertible).
MatrixXd symplecticEigenvectorSolution(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R);

/// First gain of the (k+1)-stage problem min Σ_{t=0..k}(xᵀQx + uᵀRu) + x_{k+1}ᵀQx_{k+1}, from the batch least-squares
/// problem over the stacked inputs u₀..u_k (Q, R positive definite, factored by LLᵀ).
MatrixXd batchFirstGain(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R, int horizon);

/// The cart-table model of one axis, x = (c, ċ, c̈), u = jerk, p = c − (z_c/g) c̈ (Wenk & Röfer 2014, eq. (17)), and
/// Katayama's augmented system x̃ = (e, Δx) with Ã = [[1, CA], [0, A]], B̃ = [CB; B].
struct CartTableReference {
  MatrixXd A, B, C, augmentedA, augmentedB;
  CartTableReference(double dt, double zc, double g) : A(3, 3), B(3, 1), C(1, 3), augmentedA(4, 4), augmentedB(4, 1) {
    A << 1, dt, dt * dt / 2, 0, 1, dt, 0, 0, 1;
    B << dt * dt * dt / 6, dt * dt / 2, dt;
    C << 1, 0, -zc / g;
    augmentedA.setZero();
    augmentedA(0, 0) = 1;
    augmentedA.block(0, 1, 1, 3) = C * A;
    augmentedA.block(1, 1, 3, 3) = A;
    augmentedB.topRows(1) = C * B;
    augmentedB.bottomRows(3) = B;
  }
};

/// ρ(M), the largest eigenvalue modulus, from Eigen's complex Schur form: the one eigen-solver the control tests
/// use, so that no fixed-size EigenSolver is compiled for them. These references are compiled once, in
/// support/lqr_reference.cpp (kickdyn_test_control, with control/dare.hpp's checks), not in every program.
double spectralRadius(const MatrixXd& matrix);

/// A seeded random matrix with entries uniform in [−1, 1].
inline MatrixXd randomMatrix(std::mt19937& random, Eigen::Index rows, Eigen::Index cols) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    m(i) = uniform(random);
  }
  return m;
}

}  // namespace kickdyn::test
