// The whole kick-engine cycle (joint-motion estimate, ZMP of the estimate, balancer, COM IK with the kick leg,
// limits) for both balancers, on the built-in plant. Each benchmark iteration is one engine update() during the kick
// phase; the engine is restarted when the kick is over. Statistics: median, p99 and max over the repetitions.
#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/simulated_plant.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

namespace {

double maxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
double p99Of(const std::vector<double>& v) {
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t index = static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size() - 1) + 0.5);
  return sorted[index];
}

void runCycles(benchmark::State& state, kickdyn::BalancerKind balancer) {
  kickdyn::KickEngineConfig<double> config;
  config.balancer = balancer;
  kickdyn::KickEngine<double> engine(config);
  kickdyn::SimulatedPlant<double> plant(engine.model(), engine.stance(), engine.cycleTime(), engine.commandDelay(),
                                        engine.torsoLinkIndex(), engine.kickLinkIndex(), 1U);
  kickdyn::SensorInput<double> input = engine.makeSensorInput();
  kickdyn::JointCommands<double> commands = engine.makeCommands();
  kickdyn::KickRequest<double> request;
  for (auto _ : state) {
    state.PauseTiming();
    if (engine.phase() != kickdyn::KickPhase::ShiftZmp && engine.phase() != kickdyn::KickPhase::Kick &&
        engine.phase() != kickdyn::KickPhase::ReturnZmp) {
      engine.start(request);
    }
    plant.sense(input);
    state.ResumeTiming();
    benchmark::DoNotOptimize(engine.update(input, commands));
    state.PauseTiming();
    plant.step(commands);
    state.ResumeTiming();
  }
}

void BM_KickCyclePreview(benchmark::State& state) { runCycles(state, kickdyn::BalancerKind::Preview); }
void BM_KickCycleLqr(benchmark::State& state) { runCycles(state, kickdyn::BalancerKind::Lqr); }

}  // namespace

BENCHMARK(BM_KickCyclePreview)->Unit(benchmark::kMicrosecond)->Iterations(300)->ComputeStatistics("p99", p99Of)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_KickCycleLqr)->Unit(benchmark::kMicrosecond)->Iterations(300)->ComputeStatistics("p99", p99Of)->ComputeStatistics("max", maxOf);

BENCHMARK_MAIN();
