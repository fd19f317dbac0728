// Kick-foot trajectory timings: spline construction, one evaluation (position, velocity, acceleration) beside
// Eigen's unsupported Spline on the same curve, the exact reach maximum, and the full build with speed search.
#include "kickdyn/kick/kick_foot_trajectory.hpp"
#include "kickdyn/robots/nao_kick_geometry.hpp"

#include <benchmark/benchmark.h>
#include <unsupported/Eigen/Splines>

#include <algorithm>
#include <vector>

namespace {

double maxOf(const std::vector<double>& values) { return *std::max_element(values.begin(), values.end()); }

kickdyn::KickRequest<double> request(double y, double degrees, double speed) {
  kickdyn::KickRequest<double> r;
  r.ball = Eigen::Vector2d(0.15, y);
  r.direction = kickdyn::KickRequest<double>::directionFromDegrees(degrees);
  r.duration = 0.9;
  r.speed = speed;
  return r;
}

const kickdyn::KickFootTrajectory<double>& reducedKick() {
  static const kickdyn::KickFootTrajectory<double> trajectory = [] {
    kickdyn::KickFootTrajectory<double> t;
    (void)t.build(kickdyn::nao::kickGeometry<double>(), request(-0.1, -10, 2.5));
    return t;
  }();
  return trajectory;
}

void BM_SplineConstruction(benchmark::State& state) {
  const auto& kick = reducedKick();
  const Eigen::Matrix<double, 6, 1> knots = kick.knots();
  const Eigen::Matrix<double, 3, 6> points = kick.referencePoints();
  kickdyn::ClampedCubicBSpline<double, 3, 6> spline;
  for (auto _ : state) {
    benchmark::DoNotOptimize(spline.interpolate(knots, points));
    benchmark::ClobberMemory();
  }
}

void BM_SplineEvaluate(benchmark::State& state) {
  const auto& spline = reducedKick().spline();
  Eigen::Vector3d p;
  Eigen::Vector3d v;
  Eigen::Vector3d a;
  double t = 0;
  for (auto _ : state) {
    spline.evaluate(t, p, v, a);
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(v);
    benchmark::DoNotOptimize(a);
    t = t >= 0.9 ? 0.0 : t + 0.0123;
  }
}

void BM_EigenSplineEvaluate(benchmark::State& state) {
  const auto& spline = reducedKick().spline();
  const Eigen::Spline<double, 3, 3> eigen_spline(spline.knotVector().transpose(), spline.controlPoints());
  double t = 0;
  for (auto _ : state) {
    Eigen::Matrix<double, 3, 3> derivatives = eigen_spline.derivatives(t, 2);
    benchmark::DoNotOptimize(derivatives);
    t = t >= 0.9 ? 0.0 : t + 0.0123;
  }
}

void BM_FarthestPoint(benchmark::State& state) {
  const auto& kick = reducedKick();
  for (auto _ : state) {
    benchmark::DoNotOptimize(kickdyn::farthestPoint(kick.spline(), kick.kickHip()));
  }
}

void buildRepeatedly(benchmark::State& state, const kickdyn::KickRequest<double>& kick) {
  const auto geometry = kickdyn::nao::kickGeometry<double>();
  kickdyn::KickFootTrajectory<double> trajectory;
  for (auto _ : state) {
    benchmark::DoNotOptimize(trajectory.build(geometry, kick));
    benchmark::ClobberMemory();
  }
  state.counters["reduced"] = trajectory.speedReduced() ? 1 : 0;
}

// The full build including the speed search: the requested 2.5 m/s is out of reach and is lowered.
void BM_KickTrajectoryBuild(benchmark::State& state) { buildRepeatedly(state, request(-0.1, -10, 2.5)); }

// The requested speed is feasible: no search.
void BM_KickTrajectoryBuildNoSearch(benchmark::State& state) { buildRepeatedly(state, request(-0.1, 0, 1.0)); }

void BM_KickTrajectoryBuildFloat(benchmark::State& state) {
  const auto geometry = kickdyn::nao::kickGeometry<float>();
  kickdyn::KickRequest<float> kick;
  kick.ball = Eigen::Vector2f(0.15f, -0.1f);
  kick.direction = kickdyn::KickRequest<float>::directionFromDegrees(-10.0f);
  kick.speed = 2.5f;
  kickdyn::KickFootTrajectory<float> trajectory;
  for (auto _ : state) {
    benchmark::DoNotOptimize(trajectory.build(geometry, kick));
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK(BM_SplineConstruction)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_SplineEvaluate)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_EigenSplineEvaluate)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_FarthestPoint)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_KickTrajectoryBuild)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_KickTrajectoryBuildNoSearch)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_KickTrajectoryBuildFloat)->ComputeStatistics("max", maxOf);

BENCHMARK_MAIN();
