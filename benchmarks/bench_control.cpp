// Control timings: the preview gains (DARE of the augmented cart-table model plus Gp(1..N)), one preview update
// (both axes), the finite-horizon gain of the 6×6 balancer model, and one full LQR balancer cycle.
#include "kickdyn/control/finite_horizon_lqr.hpp"
#include "kickdyn/control/preview_controller.hpp"
#include "kickdyn/control/zmp_lqr_balancer.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

namespace {

double maxOf(const std::vector<double>& values) { return *std::max_element(values.begin(), values.end()); }

kickdyn::PreviewParameters<double> kajita(int steps) {
  kickdyn::PreviewParameters<double> parameters;
  parameters.dt = 0.005;
  parameters.com_height = 0.814;
  parameters.r = 1e-6;
  parameters.preview_steps = steps;
  return parameters;
}

/// NAO-like ZMP derivatives of the four support-leg joints (cart-table-like: ∂p/∂θ̈ ≈ −(z/g)·∂p/∂θ).
kickdyn::SupportLegZmpDerivatives<double> naoLikeDerivatives() {
  kickdyn::SupportLegZmpDerivatives<double> d;
  d.hip_pitch << 0.08, 0.001, -0.0018, 0.01, 0.0, -0.0002;
  d.ankle_pitch << -0.17, 0.0, 0.0036, -0.01, 0.0, 0.0002;
  d.hip_roll << 0.01, 0.0, -0.0002, 0.09, 0.001, -0.002;
  d.ankle_roll << -0.02, 0.0, 0.0004, -0.16, 0.0, 0.0035;
  return d;
}

void BM_PreviewGains(benchmark::State& state) {
  const auto parameters = kajita(static_cast<int>(state.range(0)));
  kickdyn::PreviewGains<double> gains;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kickdyn::computePreviewGains(parameters, gains));
    benchmark::ClobberMemory();
  }
}

void BM_PreviewUpdate(benchmark::State& state) {
  kickdyn::PreviewController<double> controller(kajita(static_cast<int>(state.range(0))));
  Eigen::Matrix<double, 2, Eigen::Dynamic> plan = Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, 4000);
  plan.rightCols(2000).setConstant(0.05);
  kickdyn::PreviewStep<double> step;
  Eigen::Index k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller.update(plan, k, step));
    benchmark::ClobberMemory();
    k = k + 1 < 3000 ? k + 1 : 0;
  }
}

void BM_FiniteHorizonGain(benchmark::State& state) {
  kickdyn::ZmpLqrBalancer<double> balancer(kickdyn::ZmpLqrBalancerParameters<double>{});
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 2> B;
  kickdyn::ZmpLqrBalancer<double>::buildLinearModel(naoLikeDerivatives(), balancer.parameters(), A, B);
  kickdyn::FiniteHorizonLqr<double, 6, 2> lqr;
  Eigen::Matrix<double, 2, 6> gain;
  const int horizon = static_cast<int>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(lqr.computeGain(A, B, balancer.Q(), balancer.R(), horizon, gain));
    benchmark::ClobberMemory();
  }
}

void BM_LqrBalancerCycle(benchmark::State& state) {
  kickdyn::ZmpLqrBalancerParameters<double> parameters;
  parameters.horizon = static_cast<int>(state.range(0));
  kickdyn::ZmpLqrBalancer<double> balancer(parameters);
  const auto derivatives = naoLikeDerivatives();
  kickdyn::ZmpLqrBalancerStep<double> step;
  const Eigen::Vector2d demanded(0.03, -0.003);
  for (auto _ : state) {
    benchmark::DoNotOptimize(balancer.update(derivatives, Eigen::Vector2d(0.031, -0.002), demanded, step));
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK(BM_PreviewGains)->Arg(50)->Arg(100)->Arg(320)->Unit(benchmark::kMicrosecond)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_PreviewUpdate)->Arg(50)->Arg(100)->Arg(320)->Unit(benchmark::kNanosecond)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_FiniteHorizonGain)->Arg(50)->Arg(100)->Arg(300)->Unit(benchmark::kMicrosecond)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_LqrBalancerCycle)->Arg(50)->Arg(100)->Arg(300)->Unit(benchmark::kMicrosecond)->ComputeStatistics("max", maxOf);

BENCHMARK_MAIN();
