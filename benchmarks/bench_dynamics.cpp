// Balance-estimation timings on the NAO V5 rooted at the left sole, all 24 joints independent: forward kinematics,
// ground wrench + ZMP, ZMP + all 2×72 derivatives. The same quantities from KDL (Debian liborocos-kdl-dev) when it
// was found at configure time: its tree RNE with six virtual base joints that read out the ground wrench, and its
// derivatives by central differences (KDL has no analytic RNEA derivatives).
#include <benchmark/benchmark.h>

#include "kickdyn/dynamics/zmp.hpp"
#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/robots/nao.hpp"

#ifdef KICKDYN_BENCH_HAS_KDL
#include <kdl/tree.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#endif

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

double maxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

struct NaoState {
  kickdyn::RobotDescription description = kickdyn::nao::description(kickdyn::nao::Version::V5);
  kickdyn::Model<double> model{description, "l_sole", kickdyn::MimicHandling::Independent};
  Eigen::VectorXd q, qd, qdd;

  NaoState() : q(model.numCoordinates()), qd(model.numCoordinates()), qdd(model.numCoordinates()) {
    std::mt19937 rng(2014);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (Eigen::Index i = 0; i < model.numCoordinates(); ++i) {
      const kickdyn::JointDescription* joint = description.findJoint(model.coordinateName(i));
      q(i) = joint->lower + (joint->upper - joint->lower) * (0.25 + 0.5 * unit(rng));
      qd(i) = 2.0 * (2.0 * unit(rng) - 1.0);
      qdd(i) = 20.0 * (2.0 * unit(rng) - 1.0);
    }
  }
};

const NaoState& nao() {
  static const NaoState state;
  return state;
}

void BM_NaoForwardKinematics(benchmark::State& state) {
  const auto& nao_state = nao();
  kickdyn::Workspace<double> workspace(nao_state.model);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        kickdyn::computeForwardKinematics(nao_state.model, workspace, nao_state.q, nao_state.qd, nao_state.qdd));
    benchmark::ClobberMemory();
  }
}

void BM_NaoWrenchZmp(benchmark::State& state) {
  const auto& nao_state = nao();
  kickdyn::Workspace<double> workspace(nao_state.model);
  const kickdyn::ZmpSettings<double> settings;
  kickdyn::GroundWrench<double> wrench;
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
  for (auto _ : state) {
    benchmark::DoNotOptimize(kickdyn::computeZmp(nao_state.model, workspace, nao_state.q, nao_state.qd, nao_state.qdd,
                                                 settings, wrench, zmp));
    benchmark::DoNotOptimize(zmp.data());
    benchmark::ClobberMemory();
  }
}

/// One computeZmpDerivatives overload per repetition, chosen by the result type.
template <typename Derivatives>
void timeZmpDerivatives(benchmark::State& state) {
  const auto& nao_state = nao();
  kickdyn::Workspace<double> workspace(nao_state.model);
  Derivatives derivatives(nao_state.model);
  const kickdyn::ZmpSettings<double> settings;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kickdyn::computeZmpDerivatives(nao_state.model, workspace, nao_state.q, nao_state.qd,
                                                            nao_state.qdd, settings, derivatives));
    benchmark::DoNotOptimize(derivatives.dzmp_dq.data());
    benchmark::ClobberMemory();
  }
}

/// The "ZMP + all 2×72 derivatives": the ZMP-only call (ZmpOnlyDerivatives), which forms the ZMP rows
/// directly and not the 6×72 wrench derivatives; BM_NaoWrenchAndZmpDerivatives times the full call.
void BM_NaoZmpDerivatives(benchmark::State& state) { timeZmpDerivatives<kickdyn::ZmpOnlyDerivatives<double>>(state); }

/// Wrench, ZMP, the 6×72 wrench derivatives and the 2×72 ZMP derivatives (ZmpDerivatives).
void BM_NaoWrenchAndZmpDerivatives(benchmark::State& state) {
  timeZmpDerivatives<kickdyn::ZmpDerivatives<double>>(state);
}

#ifdef KICKDYN_BENCH_HAS_KDL

/// The same re-rooted tree as a KDL::Tree: six massless virtual joints (Tx, Ty, Tz, Rx, Ry, Rz at the sole origin,
/// always at zero) carry the robot, so their RNE torques are the ground wrench (f; τ about the sole origin).
struct KdlNao {
  KDL::Tree tree{"ground"};
  std::vector<std::string> body_segment;
  unsigned joints = 0;

  explicit KdlNao(const kickdyn::Model<double>& model) {
    const KDL::Joint::JointType virtual_types[] = {KDL::Joint::TransX, KDL::Joint::TransY, KDL::Joint::TransZ,
                                                   KDL::Joint::RotX,   KDL::Joint::RotY,   KDL::Joint::RotZ};
    std::string parent = "ground";
    for (int k = 0; k < 6; ++k) {
      const std::string name = "virtual" + std::to_string(k);
      tree.addSegment(KDL::Segment(name, KDL::Joint(name, virtual_types[k])), parent);
      parent = name;
    }
    const auto& root = model.rootInertia();
    tree.addSegment(KDL::Segment("body0", KDL::Joint("body0_fixed", KDL::Joint::None), KDL::Frame::Identity(),
                                 KDL::RigidBodyInertia(root.mass, toKdl(root.com()), toKdlRotational(root.inertiaAboutCom()))),
                    parent);
    body_segment.push_back("body0");
    for (Eigen::Index i = 1; i < model.numBodies(); ++i) {
      const auto& body = model.body(i);
      const KDL::Frame placement(toKdl(body.parent_R_joint), toKdl(body.parent_p_joint));
      const KDL::Joint joint(body.joint_name, toKdl(body.parent_p_joint), toKdl(body.parent_R_joint.col(2).eval()),
                             KDL::Joint::RotAxis);
      const std::string name = "body" + std::to_string(i);
      tree.addSegment(KDL::Segment(name, joint, placement,
                                   KDL::RigidBodyInertia(body.mass, toKdl(body.com), toKdlRotational(body.inertia_about_com))),
                      body_segment[static_cast<std::size_t>(body.parent)]);
      body_segment.push_back(name);
    }
    joints = tree.getNrOfJoints();
  }

  static KDL::Vector toKdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }
  static KDL::Rotation toKdl(const Eigen::Matrix3d& r) {
    return KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  }
  static KDL::RotationalInertia toKdlRotational(const Eigen::Matrix3d& i) {
    return KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2));
  }
};

/// KDL joint-space state: the virtual joints at rest, then one KDL joint per body in model order.
struct KdlState {
  KDL::JntArray q, qd, qdd, torques;
  explicit KdlState(unsigned n) : q(n), qd(n), qdd(n), torques(n) {}
  void set(const kickdyn::Model<double>& model, const Eigen::VectorXd& mq, const Eigen::VectorXd& mqd,
           const Eigen::VectorXd& mqdd) {
    for (Eigen::Index i = 1; i < model.numBodies(); ++i) {
      const auto c = model.body(i).coordinate;
      const auto k = static_cast<unsigned>(5 + i);
      q(k) = mq(c);
      qd(k) = mqd(c);
      qdd(k) = mqdd(c);
    }
  }
};

/// (f; τ) → (τ; f) and the ZMP; returns false without ground contact.
bool kdlWrenchZmp(KDL::TreeIdSolver_RNE& solver, KdlState& s, const KDL::WrenchMap& no_external,
                  Eigen::Matrix<double, 6, 1>& wrench, Eigen::Vector2d& zmp) {
  solver.CartToJnt(s.q, s.qd, s.qdd, no_external, s.torques);
  wrench << s.torques(3), s.torques(4), s.torques(5), s.torques(0), s.torques(1), s.torques(2);
  zmp << -wrench(1) / wrench(5), wrench(0) / wrench(5);
  return wrench(5) > 0.0;
}

struct KdlFixture {
  KdlNao kdl{nao().model};
  KDL::TreeIdSolver_RNE solver{kdl.tree, KDL::Vector(0.0, 0.0, -9.81)};
  KDL::WrenchMap no_external;
  KdlState s{kdl.joints};
  KdlFixture() { s.set(nao().model, nao().q, nao().qd, nao().qdd); }
};

/// Largest |KDL − kickdyn| over the wrench components, reported in the benchmark context.
double kdlAgreement() {
  KdlFixture f;
  Eigen::Matrix<double, 6, 1> kdl_wrench;
  Eigen::Vector2d kdl_zmp;
  kdlWrenchZmp(f.solver, f.s, f.no_external, kdl_wrench, kdl_zmp);
  kickdyn::Workspace<double> workspace(nao().model);
  kickdyn::GroundWrench<double> wrench;
  kickdyn::computeGroundWrench(nao().model, workspace, nao().q, nao().qd, nao().qdd, wrench);
  return (kdl_wrench - wrench.spatial()).cwiseAbs().maxCoeff();
}

void BM_Kdl_NaoSwingSolePose(benchmark::State& state) {
  KdlFixture f;
  KDL::TreeFkSolverPos_recursive fk(f.kdl.tree);
  const auto swing_sole = nao().model.links()[static_cast<std::size_t>(nao().model.requireLink("r_sole"))];
  const std::string segment = f.kdl.body_segment[static_cast<std::size_t>(swing_sole.body)];
  KDL::Frame pose;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fk.JntToCart(f.s.q, pose, segment));
    benchmark::ClobberMemory();
  }
}

void BM_Kdl_NaoWrenchZmp(benchmark::State& state) {
  KdlFixture f;
  Eigen::Matrix<double, 6, 1> wrench;
  Eigen::Vector2d zmp;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kdlWrenchZmp(f.solver, f.s, f.no_external, wrench, zmp));
    benchmark::DoNotOptimize(zmp.data());
  }
}

void BM_Kdl_NaoZmpDerivativesCentralDifferences(benchmark::State& state) {
  KdlFixture f;
  const Eigen::Index n = nao().model.numCoordinates();
  Eigen::Matrix<double, 2, Eigen::Dynamic> dzmp(2, 3 * n);
  Eigen::Matrix<double, 6, 1> wrench;
  Eigen::Vector2d zmp, plus, minus;
  const double h = 1e-6;
  for (auto _ : state) {
    kdlWrenchZmp(f.solver, f.s, f.no_external, wrench, zmp);
    for (int which = 0; which < 3; ++which) {
      KDL::JntArray& x = which == 0 ? f.s.q : (which == 1 ? f.s.qd : f.s.qdd);
      for (unsigned k = 6; k < f.kdl.joints; ++k) {
        const double saved = x(k);
        x(k) = saved + h;
        kdlWrenchZmp(f.solver, f.s, f.no_external, wrench, plus);
        x(k) = saved - h;
        kdlWrenchZmp(f.solver, f.s, f.no_external, wrench, minus);
        x(k) = saved;
        dzmp.col(which * n + static_cast<Eigen::Index>(k) - 6) = (plus - minus) / (2 * h);
      }
    }
    benchmark::DoNotOptimize(dzmp.data());
  }
}

#endif

}  // namespace

BENCHMARK(BM_NaoForwardKinematics)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_NaoWrenchZmp)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_NaoZmpDerivatives)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_NaoWrenchAndZmpDerivatives)->ComputeStatistics("max", maxOf);
#ifdef KICKDYN_BENCH_HAS_KDL
BENCHMARK(BM_Kdl_NaoSwingSolePose)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_Kdl_NaoWrenchZmp)->ComputeStatistics("max", maxOf);
BENCHMARK(BM_Kdl_NaoZmpDerivativesCentralDifferences)->ComputeStatistics("max", maxOf);
#endif

int main(int argc, char** argv) {
#ifdef KICKDYN_BENCH_HAS_KDL
  benchmark::AddCustomContext("kdl", "orocos_kdl TreeIdSolver_RNE (BM_Kdl_* cases)");
  char agreement[32];
  std::snprintf(agreement, sizeof agreement, "%.3g N or N m", kdlAgreement());
  benchmark::AddCustomContext("kdl_max_wrench_difference", agreement);
#else
  benchmark::AddCustomContext("kdl", "not found at configure time: BM_Kdl_* cases skipped");
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
