// The whole kick-engine cycle (sensor check, joint-motion estimate, ZMP of the estimate, balancer, COM IK with the
// kick leg, limits) for both balancers, on the built-in plant, double, nao_kick's default request (V5, right foot,
// ball (0.15, −0.09), 0°, T = 0.9 s, v = 1 m/s requested, re-timed by start() for the joints' velocity limits).
// The two named cases use the default (Kalman) joint-motion estimate; the ...DelayedCommand cases the
// delayed-command estimate, for the estimator's share.
//
// One repetition times ONE engine update(); the engine and plant persist across repetitions (function-local state),
// so the repetitions walk through consecutive cycles of complete kicks (shift, kick, return; restarted when done).
// The aggregates over the repetitions are therefore the per-cycle distribution: median, p99 and max.
//
// The clock: every case times exactly the update() call with std::chrono's steady_clock (UseManualTime: the "Time"
// column is that wall time, "CPU" is meaningless there). Until 2026-12-14 22:00 UTC the cases paused the framework's
// timer around the plant instead (PauseTiming()/ResumeTiming()), whose own clock reads, a process-CPU-time system
// call among them, fell partly into the timed region; BM_KickCycleHarnessOnly measures that harness alone.
// BM_KickStart/<direction>: one start() (trajectory, reach check, re-timing for the joint rates: each rebuild runs
// the COM IK at every sample and every cycle of the curve), outside the cycle but at kick-request time on the robot;
// 0 = the default 0° kick, 50 and 80 = the steep kicks at (0.21, −0.06) and (0.16, −0.06).
// Run: bench_kick_cycle --benchmark_report_aggregates_only=true
#include "kickdyn/engine/kick_engine.hpp"
#include "kickdyn/engine/simulated_plant.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

namespace {

double maxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
double p99Of(const std::vector<double>& v) {
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t index = static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size() - 1) + 0.5);
  return sorted[index];
}

struct Rig {
  explicit Rig(kickdyn::BalancerKind balancer,
               kickdyn::JointEstimateKind estimate = kickdyn::JointEstimateKind::Kalman)
      : engine(configFor(balancer, estimate)),
        plant(newPlant(engine)),
        input(engine.makeSensorInput()),
        commands(engine.makeCommands()) {}
  static kickdyn::KickEngineConfig<double> configFor(kickdyn::BalancerKind balancer,
                                                     kickdyn::JointEstimateKind estimate) {
    kickdyn::KickEngineConfig<double> config;
    config.balancer = balancer;
    config.joint_estimate = estimate;
    return config;
  }
  static std::unique_ptr<kickdyn::SimulatedPlant<double>> newPlant(const kickdyn::KickEngine<double>& engine) {
    return std::make_unique<kickdyn::SimulatedPlant<double>>(engine.model(), engine.stance(), engine.cycleTime(),
                                                             engine.commandDelay(), engine.torsoLinkIndex(),
                                                             engine.kickLinkIndex(), 1U);
  }
  kickdyn::KickEngine<double> engine;
  std::unique_ptr<kickdyn::SimulatedPlant<double>> plant;
  kickdyn::SensorInput<double> input;
  kickdyn::JointCommands<double> commands;
};

// A new kick (and a fresh plant) once the last one is over.
void restartWhenDone(Rig& rig) {
  const kickdyn::KickPhase phase = rig.engine.phase();
  if (phase != kickdyn::KickPhase::ShiftZmp && phase != kickdyn::KickPhase::Kick &&
      phase != kickdyn::KickPhase::ReturnZmp) {
    rig.plant = Rig::newPlant(rig.engine);
    rig.commands = rig.engine.makeCommands();
    kickdyn::KickRequest<double> request;
    request.ball << 0.15, -0.09;  // nao_kick's default ball
    benchmark::DoNotOptimize(rig.engine.start(request));
  }
}

// The former PauseTiming() loop with update() moved out of the timed region: what the pauses themselves added to
// the figures before 2026-12-14 22:00 UTC.
void runHarnessOnly(benchmark::State& state, Rig& rig) {
  for (auto _ : state) {
    state.PauseTiming();
    restartWhenDone(rig);
    rig.plant->sense(rig.input);
    benchmark::DoNotOptimize(rig.engine.update(rig.input, rig.commands));
    state.ResumeTiming();
    state.PauseTiming();
    rig.plant->step(rig.commands);
    state.ResumeTiming();
  }
}

// The plant and the restarts outside any timing; each repetition reports the wall time of its update() alone.
void runCycle(benchmark::State& state, Rig& rig) {
  for (auto _ : state) {
    restartWhenDone(rig);
    rig.plant->sense(rig.input);
    const auto begin = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(rig.engine.update(rig.input, rig.commands));
    const auto end = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(end - begin).count());
    rig.plant->step(rig.commands);
  }
}

void BM_KickCyclePreview(benchmark::State& state) {
  static Rig rig(kickdyn::BalancerKind::Preview);
  runCycle(state, rig);
}
void BM_KickCycleLqr(benchmark::State& state) {
  static Rig rig(kickdyn::BalancerKind::Lqr);
  runCycle(state, rig);
}
void BM_KickCyclePreviewDelayedCommand(benchmark::State& state) {
  static Rig rig(kickdyn::BalancerKind::Preview, kickdyn::JointEstimateKind::DelayedCommand);
  runCycle(state, rig);
}
void BM_KickCycleLqrDelayedCommand(benchmark::State& state) {
  static Rig rig(kickdyn::BalancerKind::Lqr, kickdyn::JointEstimateKind::DelayedCommand);
  runCycle(state, rig);
}

void BM_KickCycleHarnessOnly(benchmark::State& state) {
  static Rig rig(kickdyn::BalancerKind::Preview);
  runHarnessOnly(state, rig);
}

void BM_KickStart(benchmark::State& state) {
  static kickdyn::KickEngine<double> engine(kickdyn::KickEngineConfig<double>{});
  kickdyn::KickRequest<double> request;
  const auto degrees = static_cast<double>(state.range(0));
  request.ball = degrees > 60 ? Eigen::Vector2d(0.16, -0.06)
                              : degrees > 30 ? Eigen::Vector2d(0.21, -0.06) : Eigen::Vector2d(0.15, -0.09);
  request.direction = kickdyn::KickRequest<double>::directionFromDegrees(degrees);
  for (auto _ : state) {
    benchmark::DoNotOptimize(engine.start(request));
  }
  state.counters["kick_duration_s"] = engine.kickDuration();
  state.counters["contact_speed"] = engine.trajectory().contactSpeed();
  state.counters["requested_speed"] = engine.requestedSpeed();
  state.counters["planned_speed"] = engine.plannedSpeed();
  state.counters["joint_rate_ratio"] = engine.jointRateRatio();  // ≤ 1: the re-timing's bound held
}

// 600 single-cycle repetitions ≈ two complete kicks of about 300 cycles each; median, p99 and max over them.
void cycleSamples(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMicrosecond)
      ->Iterations(1)
      ->Repetitions(600)
      ->ComputeStatistics("p99", p99Of)
      ->ComputeStatistics("max", maxOf);
}

}  // namespace

BENCHMARK(BM_KickCyclePreview)->UseManualTime()->Apply(cycleSamples);
BENCHMARK(BM_KickCycleLqr)->UseManualTime()->Apply(cycleSamples);
BENCHMARK(BM_KickCyclePreviewDelayedCommand)->UseManualTime()->Apply(cycleSamples);
BENCHMARK(BM_KickCycleLqrDelayedCommand)->UseManualTime()->Apply(cycleSamples);
BENCHMARK(BM_KickCycleHarnessOnly)->Apply(cycleSamples);
BENCHMARK(BM_KickStart)->Arg(0)->Arg(50)->Arg(80)->Unit(benchmark::kMillisecond)->Repetitions(5)->ComputeStatistics("max", maxOf);

BENCHMARK_MAIN();
