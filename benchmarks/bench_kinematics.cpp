// Kinematics timings: one analytic NAO leg IK (free and given HipYawPitch) and one COM IK solve on the NAO
// standing on its left foot, warm-started from the previous cycle (demand moved by 1 mm, as in a 10 ms cycle) and
// cold (5 cm of COM travel from the double-support stance).
#include "kickdyn/kinematics/com_ik.hpp"
#include "kickdyn/kinematics/nao_leg_ik.hpp"
#include "kickdyn/robots/nao.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

namespace {

double maxOf(const std::vector<double>& values) { return *std::max_element(values.begin(), values.end()); }

void BM_NaoLegIk(benchmark::State& state) {
  const kickdyn::nao::LegIk<double> leg(kickdyn::nao::description(kickdyn::nao::Version::V5),
                                        kickdyn::nao::Side::Left);
  kickdyn::PluckerTransform<double> torso_X_sole;
  torso_X_sole.rotation = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  torso_X_sole.translation << 0.02, 0.06, -0.30;
  kickdyn::nao::LegAngles<double> angles;
  const bool given = state.range(0) != 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(given ? leg.solve(torso_X_sole, 0.1, angles) : leg.solve(torso_X_sole, angles));
    benchmark::DoNotOptimize(angles.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(given ? "given HipYawPitch" : "free HipYawPitch");
}
BENCHMARK(BM_NaoLegIk)->Arg(0)->Arg(1)->ComputeStatistics("max", maxOf);

void BM_ComIk(benchmark::State& state) {
  const auto description = kickdyn::nao::description(kickdyn::nao::Version::V5);
  const kickdyn::Model<double> model(description, "l_sole");
  kickdyn::Workspace<double> workspace(model);
  kickdyn::nao::ComIk<double> com_ik(description, model);
  Eigen::VectorXd stance = Eigen::VectorXd::Zero(model.numCoordinates());
  for (const std::string side : {"L", "R"}) {
    stance(*model.coordinateIndex(side + "HipPitch")) = -0.4;
    stance(*model.coordinateIndex(side + "KneePitch")) = 0.8;
    stance(*model.coordinateIndex(side + "AnklePitch")) = -0.4;
  }
  static_cast<void>(kickdyn::computeForwardKinematics(model, workspace, stance));
  kickdyn::nao::ComIkDemand<double> demand;
  demand.com = kickdyn::centerOfMass(model, workspace);
  demand.com.y() = 0.0;
  demand.sole_X_kick_sole = kickdyn::linkPose(model, workspace, model.requireLink("r_sole"));
  demand.sole_X_kick_sole.translation.z() = 0.02;
  kickdyn::nao::ComIkResult<double> result;
  const bool warm = state.range(0) == 0;
  Eigen::VectorXd q = stance;
  static_cast<void>(com_ik.solve(model, workspace, demand, q, result));
  double iterations = 0.0;
  double calls = 0.0;
  for (auto _ : state) {
    if (warm) {
      demand.com.x() = demand.com.x() > 0.0105 ? 0.01 : 0.011;  // 1 mm per cycle, from the last solution
    } else {
      q = stance;
    }
    benchmark::DoNotOptimize(com_ik.solve(model, workspace, demand, q, result));
    benchmark::ClobberMemory();
    iterations += result.iterations;
    calls += 1.0;
  }
  state.counters["iterations"] = iterations / std::max(calls, 1.0);
  state.SetLabel(warm ? "warm, 1 mm" : "cold, 5 cm");
}
BENCHMARK(BM_ComIk)->Arg(0)->Arg(1)->ComputeStatistics("max", maxOf);

}  // namespace

BENCHMARK_MAIN();
