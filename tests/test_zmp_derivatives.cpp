// Analytic ground-wrench and ZMP derivatives against central differences and against forward-mode
// Eigen::AutoDiffScalar, on seeded random trees of several shapes and roots; the mimic chain rule; static limits. The
// ZMP-only call (ZmpOnlyDerivatives) is checked against the same AutoDiff rows wherever the full call is.
#include <catch2/catch.hpp>

#include "kickdyn/dynamics/zmp.hpp"
#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/robots/nao.hpp"
// After config.hpp: the unsupported module needs Eigen/Core first.
#include <unsupported/Eigen/AutoDiff>

#include "support/approx.hpp"
#include "support/central_difference.hpp"
#include "support/random_tree.hpp"

#include <cmath>
#include <limits>

using kickdyn::Status;
using kickdyn::test::IsApprox;
using kickdyn::test::TreeShape;

namespace {

const TreeShape kTreeShapes[] = {TreeShape::Chain, TreeShape::Star, TreeShape::Binary, TreeShape::Humanoid,
                             TreeShape::RandomRecursive};

/// (τ; f; p) as one vector, the function whose Jacobian the analytic code gives.
Eigen::VectorXd wrenchAndZmp(const kickdyn::Model<double>& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& qdd) {
  kickdyn::Workspace<double> workspace(model);
  kickdyn::GroundWrench<double> wrench;
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
  const Status status = kickdyn::computeZmp(model, workspace, q, qd, qdd, kickdyn::ZmpSettings<double>{}, wrench, zmp);
  REQUIRE(status == Status::Ok);
  Eigen::VectorXd out(8);
  out << wrench.spatial(), zmp;
  return out;
}

struct Jacobians {
  Eigen::MatrixXd dq, dqd, dqdd;  // 8×n: rows τ, f, p
};

Jacobians analytic(const kickdyn::ZmpDerivatives<double>& d) {
  Jacobians j;
  j.dq.resize(8, d.dwrench_dq.cols());
  j.dqd.resizeLike(j.dq);
  j.dqdd.resizeLike(j.dq);
  j.dq << d.dwrench_dq, d.dzmp_dq;
  j.dqd << d.dwrench_dqd, d.dzmp_dqd;
  j.dqdd << d.dwrench_dqdd, d.dzmp_dqdd;
  return j;
}

/// A state with a clearly positive vertical force, so that the ZMP quotient is well conditioned.
kickdyn::test::RandomMotion supportedMotion(const kickdyn::Model<double>& model, std::uint32_t seed) {
  for (std::uint32_t attempt = 0;; ++attempt) {
    const auto motion = kickdyn::test::randomMotion(seed + 1000 * attempt, model.numCoordinates(), 0.3);
    if (wrenchAndZmp(model, motion.q, motion.qd, motion.qdd)(5) > 0.25 * model.totalMass() * 9.81) {
      return motion;
    }
  }
}

double relativeError(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected) {
  return (actual - expected).cwiseAbs().maxCoeff() / std::max(1.0, expected.cwiseAbs().maxCoeff());
}

/// The Jacobians of computeZmp (the body-frame Newton–Euler pass, a different algorithm) by forward-mode AutoDiff.
Jacobians autodiffJacobians(const kickdyn::RobotDescription& robot, const std::string& root,
                            kickdyn::MimicHandling mimic, const kickdyn::test::RandomMotion& motion) {
  using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  using DualVector = Eigen::Matrix<Dual, Eigen::Dynamic, 1>;
  const kickdyn::Model<Dual> dual_model(robot, root, mimic);
  kickdyn::Workspace<Dual> dual_workspace(dual_model);
  const Eigen::Index n = dual_model.numCoordinates();
  Jacobians ad{Eigen::MatrixXd(8, n), Eigen::MatrixXd(8, n), Eigen::MatrixXd(8, n)};
  for (int which = 0; which < 3; ++which) {
    for (Eigen::Index k = 0; k < n; ++k) {
      DualVector q = motion.q.cast<Dual>(), qd = motion.qd.cast<Dual>(), qdd = motion.qdd.cast<Dual>();
      DualVector& seeded = which == 0 ? q : (which == 1 ? qd : qdd);
      seeded(k).derivatives()(0) = 1.0;
      kickdyn::GroundWrench<Dual> wrench;
      Eigen::Matrix<Dual, 2, 1> zmp;
      REQUIRE(kickdyn::computeZmp(dual_model, dual_workspace, q, qd, qdd, kickdyn::ZmpSettings<Dual>{}, wrench, zmp) ==
              Status::Ok);
      Eigen::MatrixXd& column = which == 0 ? ad.dq : (which == 1 ? ad.dqd : ad.dqdd);
      const kickdyn::ForceVector<Dual> w = wrench.spatial();
      for (int r = 0; r < 6; ++r) {
        column(r, k) = w(r).derivatives()(0);
      }
      column(6, k) = zmp(0).derivatives()(0);
      column(7, k) = zmp(1).derivatives()(0);
    }
  }
  return ad;
}

/// Analytic derivatives of `robot` rooted at `root` against AutoDiff of computeZmp, to `tolerance` per entry
/// (absolute and relative).
void checkAgainstAutoDiff(const kickdyn::RobotDescription& robot, const std::string& root,
                          kickdyn::MimicHandling mimic, const kickdyn::test::RandomMotion& motion, double tolerance) {
  const kickdyn::Model<double> model(robot, root, mimic);
  kickdyn::Workspace<double> workspace(model);
  kickdyn::ZmpDerivatives<double> derivatives(model);
  REQUIRE(kickdyn::computeZmpDerivatives(model, workspace, motion.q, motion.qd, motion.qdd,
                                         kickdyn::ZmpSettings<double>{}, derivatives) == Status::Ok);
  const Jacobians j = analytic(derivatives);
  const Jacobians ad = autodiffJacobians(robot, root, mimic, motion);
  CHECK_THAT(j.dq, IsApprox(ad.dq, tolerance, tolerance));
  CHECK_THAT(j.dqd, IsApprox(ad.dqd, tolerance, tolerance));
  CHECK_THAT(j.dqdd, IsApprox(ad.dqdd, tolerance, tolerance));
  // The ZMP-only call (moments about the ZMP, no 6×n wrench derivatives): the same wrench, ZMP and ZMP rows.
  kickdyn::ZmpOnlyDerivatives<double> zmp_only(model);
  REQUIRE(kickdyn::computeZmpDerivatives(model, workspace, motion.q, motion.qd, motion.qdd,
                                         kickdyn::ZmpSettings<double>{}, zmp_only) == Status::Ok);
  CHECK_THAT(zmp_only.wrench.spatial(), IsApprox(derivatives.wrench.spatial(), 1e-13, 1e-13));
  CHECK_THAT(zmp_only.zmp, IsApprox(derivatives.zmp, 1e-13, 1e-13));
  CHECK_THAT(Eigen::MatrixXd(zmp_only.dzmp_dq), IsApprox(Eigen::MatrixXd(ad.dq.bottomRows<2>()), tolerance, tolerance));
  CHECK_THAT(Eigen::MatrixXd(zmp_only.dzmp_dqd), IsApprox(Eigen::MatrixXd(ad.dqd.bottomRows<2>()), tolerance, tolerance));
  CHECK_THAT(Eigen::MatrixXd(zmp_only.dzmp_dqdd),
             IsApprox(Eigen::MatrixXd(ad.dqdd.bottomRows<2>()), tolerance, tolerance));
}

}  // namespace

TEST_CASE("wrench and ZMP derivatives equal central differences", "[dynamics][derivatives]") {
  for (TreeShape shape : kTreeShapes) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      kickdyn::test::RandomTreeOptions options;
      options.shape = shape;
      options.links = 10;
      options.with_mimic = seed == 3;
      const auto robot = kickdyn::test::randomTree(seed, options);
      for (const std::string root : {"link0", "link6"}) {
        INFO(robot.name << " rooted at " << root);
        const kickdyn::Model<double> model(robot, root);
        kickdyn::Workspace<double> workspace(model);
        kickdyn::ZmpDerivatives<double> derivatives(model);
        const auto motion = supportedMotion(model, seed);
        REQUIRE(kickdyn::computeZmpDerivatives(model, workspace, motion.q, motion.qd, motion.qdd,
                                               kickdyn::ZmpSettings<double>{}, derivatives) == Status::Ok);
        const Jacobians j = analytic(derivatives);
        const double h = 1e-5;
        const auto fd_q = kickdyn::test::centralDifferenceJacobian(
            [&](const Eigen::VectorXd& x) { return wrenchAndZmp(model, x, motion.qd, motion.qdd); }, motion.q, h);
        const auto fd_qd = kickdyn::test::centralDifferenceJacobian(
            [&](const Eigen::VectorXd& x) { return wrenchAndZmp(model, motion.q, x, motion.qdd); }, motion.qd, h);
        const auto fd_qdd = kickdyn::test::centralDifferenceJacobian(
            [&](const Eigen::VectorXd& x) { return wrenchAndZmp(model, motion.q, motion.qd, x); }, motion.qdd, h);
        CHECK(relativeError(j.dq, fd_q) < 1e-7);
        CHECK(relativeError(j.dqd, fd_qd) < 1e-7);
        CHECK(relativeError(j.dqdd, fd_qdd) < 1e-7);
        CHECK_THAT(derivatives.wrench.spatial(), IsApprox(wrenchAndZmp(model, motion.q, motion.qd, motion.qdd)
                                                              .head<6>()
                                                              .eval(),
                                                          1e-12, 1e-12));
      }
    }
  }
}

TEST_CASE("wrench and ZMP derivatives equal forward-mode automatic differentiation", "[dynamics][derivatives]") {
  for (TreeShape shape : kTreeShapes) {
    kickdyn::test::RandomTreeOptions options;
    options.shape = shape;
    options.links = 11;
    options.with_mimic = true;
    const auto robot = kickdyn::test::randomTree(40 + static_cast<std::uint32_t>(shape), options);
    INFO(robot.name);
    const kickdyn::Model<double> model(robot, "link7");
    checkAgainstAutoDiff(robot, "link7", model.mimicHandling(), supportedMotion(model, 5), 1e-11);
  }
}

TEST_CASE("coupled mimic columns are the chain rule of the independent columns", "[dynamics][derivatives]") {
  kickdyn::test::RandomTreeOptions options;
  options.shape = TreeShape::Humanoid;
  options.links = 12;
  options.with_mimic = true;
  const auto robot = kickdyn::test::randomTree(77, options);
  const kickdyn::Model<double> coupled(robot, "link9", kickdyn::MimicHandling::Coupled);
  const kickdyn::Model<double> independent(robot, "link9", kickdyn::MimicHandling::Independent);
  std::string mimic_name, leader_name;
  double k = 0, c = 0;
  for (const auto& joint : robot.joints) {
    if (joint.mimic) {
      mimic_name = joint.name;
      leader_name = joint.mimic->joint;
      k = joint.mimic->multiplier;
      c = joint.mimic->offset;
    }
  }
  const auto motion = kickdyn::test::randomMotion(3, coupled.numCoordinates(), 0.3);
  // The same physical motion in independent coordinates.
  Eigen::VectorXd q(independent.numCoordinates()), qd(q.size()), qdd(q.size());
  for (Eigen::Index i = 0; i < independent.numCoordinates(); ++i) {
    const std::string& name = independent.coordinateName(i);
    if (name == mimic_name) {
      const Eigen::Index leader = *coupled.coordinateIndex(leader_name);
      q(i) = k * motion.q(leader) + c;
      qd(i) = k * motion.qd(leader);
      qdd(i) = k * motion.qdd(leader);
    } else {
      const Eigen::Index from = *coupled.coordinateIndex(name);
      q(i) = motion.q(from);
      qd(i) = motion.qd(from);
      qdd(i) = motion.qdd(from);
    }
  }
  kickdyn::Workspace<double> coupled_workspace(coupled), independent_workspace(independent);
  kickdyn::ZmpDerivatives<double> dc(coupled), di(independent);
  const kickdyn::ZmpSettings<double> settings;
  const Status sc = kickdyn::computeZmpDerivatives(coupled, coupled_workspace, motion.q, motion.qd, motion.qdd,
                                                   settings, dc);
  const Status si = kickdyn::computeZmpDerivatives(independent, independent_workspace, q, qd, qdd, settings, di);
  REQUIRE(sc == si);
  CHECK_THAT(dc.wrench.spatial(), IsApprox(di.wrench.spatial(), 1e-12, 1e-12));
  const Eigen::Index mimic_column = *independent.coordinateIndex(mimic_name);
  const auto jc = analytic(dc);
  const auto ji = analytic(di);
  for (const auto& [coupled_j, independent_j] :
       {std::pair{&jc.dq, &ji.dq}, std::pair{&jc.dqd, &ji.dqd}, std::pair{&jc.dqdd, &ji.dqdd}}) {
    for (Eigen::Index i = 0; i < coupled.numCoordinates(); ++i) {
      const std::string& name = coupled.coordinateName(i);
      Eigen::VectorXd expected = independent_j->col(*independent.coordinateIndex(name));
      if (name == leader_name) {
        expected += k * independent_j->col(mimic_column);
      }
      if (sc == Status::Ok) {
        CHECK_THAT(Eigen::VectorXd(coupled_j->col(i)), IsApprox(expected, 1e-12, 1e-12));
      } else {
        CHECK_THAT(Eigen::VectorXd(coupled_j->col(i).head<6>()), IsApprox(Eigen::VectorXd(expected.head<6>()), 1e-12, 1e-12));
      }
    }
  }
}

TEST_CASE("static states: no rate dependence at rest, NaN ZMP without contact", "[dynamics][derivatives]") {
  kickdyn::test::RandomTreeOptions options;
  options.links = 9;
  const auto robot = kickdyn::test::randomTree(13, options);
  const kickdyn::Model<double> model(robot, "link3");
  kickdyn::Workspace<double> workspace(model);
  kickdyn::ZmpDerivatives<double> derivatives(model);
  const auto motion = kickdyn::test::randomMotion(2, model.numCoordinates());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.numCoordinates());
  REQUIRE(kickdyn::computeZmpDerivatives(model, workspace, motion.q, zero, zero, kickdyn::ZmpSettings<double>{},
                                         derivatives) == Status::Ok);
  CHECK(derivatives.dwrench_dqd.cwiseAbs().maxCoeff() == 0.0);
  CHECK(derivatives.dzmp_dqd.cwiseAbs().maxCoeff() == 0.0);
  kickdyn::ZmpSettings<double> upside_down;
  upside_down.gravity = Eigen::Vector3d(0, 0, 9.81);
  CHECK(kickdyn::computeZmpDerivatives(model, workspace, motion.q, zero, zero, upside_down, derivatives) ==
        Status::NoGroundContact);
  CHECK(derivatives.dzmp_dq.array().isNaN().all());
  CHECK(derivatives.zmp.array().isNaN().all());
  CHECK(derivatives.dwrench_dqdd.allFinite());
  kickdyn::ZmpDerivatives<double> wrong_size(kickdyn::Model<double>(kickdyn::test::randomTree(1, {}), "link0"));
  CHECK(kickdyn::computeZmpDerivatives(model, workspace, motion.q, zero, zero, kickdyn::ZmpSettings<double>{},
                                       wrong_size) == Status::DimensionMismatch);

  kickdyn::ZmpOnlyDerivatives<double> zmp_only(model);
  REQUIRE(kickdyn::computeZmpDerivatives(model, workspace, motion.q, zero, zero, kickdyn::ZmpSettings<double>{},
                                         zmp_only) == Status::Ok);
  CHECK(zmp_only.dzmp_dqd.cwiseAbs().maxCoeff() == 0.0);
  CHECK(kickdyn::computeZmpDerivatives(model, workspace, motion.q, zero, zero, upside_down, zmp_only) ==
        Status::NoGroundContact);
  CHECK(zmp_only.zmp.array().isNaN().all());
  CHECK(zmp_only.dzmp_dq.array().isNaN().all());
  CHECK(zmp_only.dzmp_dqd.array().isNaN().all());
  CHECK(zmp_only.dzmp_dqdd.array().isNaN().all());
  CHECK_THAT(zmp_only.wrench.spatial(), IsApprox(derivatives.wrench.spatial(), 1e-13, 1e-13));
  Eigen::VectorXd poisoned = zero;
  poisoned(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(kickdyn::computeZmpDerivatives(model, workspace, motion.q, poisoned, zero, kickdyn::ZmpSettings<double>{},
                                       zmp_only) == Status::InvalidInput);
  kickdyn::ZmpOnlyDerivatives<double> wrong_zmp_size(
      kickdyn::Model<double>(kickdyn::test::randomTree(1, {}), "link0"));
  CHECK(kickdyn::computeZmpDerivatives(model, workspace, motion.q, zero, zero, kickdyn::ZmpSettings<double>{},
                                       wrong_zmp_size) == Status::DimensionMismatch);
}

TEMPLATE_TEST_CASE("float derivatives follow the double derivatives", "[dynamics][derivatives]", float, double) {
  kickdyn::test::RandomTreeOptions options;
  options.shape = TreeShape::Humanoid;
  options.links = 13;
  const auto robot = kickdyn::test::randomTree(5, options);
  const kickdyn::Model<double> reference(robot, "link12");
  const kickdyn::Model<TestType> model(robot, "link12");
  kickdyn::Workspace<double> reference_workspace(reference);
  kickdyn::Workspace<TestType> workspace(model);
  kickdyn::ZmpDerivatives<double> expected(reference);
  kickdyn::ZmpDerivatives<TestType> actual(model);
  const kickdyn::test::RandomMotion motion = supportedMotion(reference, 9);
  REQUIRE(kickdyn::computeZmpDerivatives(reference, reference_workspace, motion.q, motion.qd, motion.qdd,
                                         kickdyn::ZmpSettings<double>{}, expected) == Status::Ok);
  const Eigen::Matrix<TestType, Eigen::Dynamic, 1> q = motion.q.template cast<TestType>();
  const Eigen::Matrix<TestType, Eigen::Dynamic, 1> qd = motion.qd.template cast<TestType>();
  const Eigen::Matrix<TestType, Eigen::Dynamic, 1> qdd = motion.qdd.template cast<TestType>();
  REQUIRE(kickdyn::computeZmpDerivatives(model, workspace, q, qd, qdd, kickdyn::ZmpSettings<TestType>{}, actual) ==
          Status::Ok);
  const TestType tol = kickdyn::test::epsilons<TestType>(2e4);
  const auto scale = [](const auto& m) { return std::max(TestType(1), TestType(m.cwiseAbs().maxCoeff())); };
  CHECK_THAT(actual.dwrench_dq, IsApprox(expected.dwrench_dq.template cast<TestType>().eval(), tol * scale(expected.dwrench_dq)));
  CHECK_THAT(actual.dwrench_dqd, IsApprox(expected.dwrench_dqd.template cast<TestType>().eval(), tol * scale(expected.dwrench_dqd)));
  CHECK_THAT(actual.dzmp_dq, IsApprox(expected.dzmp_dq.template cast<TestType>().eval(), tol * scale(expected.dzmp_dq)));
  CHECK_THAT(actual.dzmp_dqdd, IsApprox(expected.dzmp_dqdd.template cast<TestType>().eval(), tol));
  kickdyn::ZmpOnlyDerivatives<TestType> zmp_only(model);
  REQUIRE(kickdyn::computeZmpDerivatives(model, workspace, q, qd, qdd, kickdyn::ZmpSettings<TestType>{}, zmp_only) ==
          Status::Ok);
  CHECK_THAT(zmp_only.dzmp_dq, IsApprox(expected.dzmp_dq.template cast<TestType>().eval(), tol * scale(expected.dzmp_dq)));
  CHECK_THAT(zmp_only.dzmp_dqd, IsApprox(expected.dzmp_dqd.template cast<TestType>().eval(), tol * scale(expected.dzmp_dqd)));
  CHECK_THAT(zmp_only.dzmp_dqdd, IsApprox(expected.dzmp_dqdd.template cast<TestType>().eval(), tol));
}

TEST_CASE("axis-aligned trees (permutation dynamics frames): derivatives equal differences and AutoDiff",
          "[dynamics][derivatives]") {
  for (TreeShape shape : kTreeShapes) {
    kickdyn::test::RandomTreeOptions options;
    options.shape = shape;
    options.links = 11;
    options.with_mimic = true;
    options.axis_aligned = true;
    const auto robot = kickdyn::test::randomTree(60 + static_cast<std::uint32_t>(shape), options);
    for (kickdyn::MimicHandling mimic : {kickdyn::MimicHandling::Coupled, kickdyn::MimicHandling::Independent}) {
      for (const std::string root : {"link0", "link7"}) {
        INFO(robot.name << " rooted at " << root << (mimic == kickdyn::MimicHandling::Coupled ? " coupled" : ""));
        const kickdyn::Model<double> model(robot, root, mimic);
        const auto motion = supportedMotion(model, 21);
        checkAgainstAutoDiff(robot, root, mimic, motion, 1e-11);
        kickdyn::Workspace<double> workspace(model);
        kickdyn::ZmpDerivatives<double> derivatives(model);
        REQUIRE(kickdyn::computeZmpDerivatives(model, workspace, motion.q, motion.qd, motion.qdd,
                                               kickdyn::ZmpSettings<double>{}, derivatives) == Status::Ok);
        const Jacobians j = analytic(derivatives);
        const auto fd_q = kickdyn::test::centralDifferenceJacobian(
            [&](const Eigen::VectorXd& x) { return wrenchAndZmp(model, x, motion.qd, motion.qdd); }, motion.q, 1e-5);
        CHECK(relativeError(j.dq, fd_q) < 1e-7);
      }
    }
  }
}

TEST_CASE("SymmetricMatrix3::rotatedAboutX is Rx M Rx transposed", "[dynamics][derivatives]") {
  const Eigen::Matrix3d a = kickdyn::test::randomMotion(3, 9).q.reshaped(3, 3);
  const Eigen::Matrix3d m = a + a.transpose();
  const double beta = 0.7;
  const Eigen::Matrix3d rx = Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto rotated = kickdyn::SymmetricMatrix3<double>::fromMatrix(m).rotatedAboutX(
      std::cos(beta), std::sin(beta), std::cos(2 * beta), std::sin(2 * beta));
  CHECK_THAT(rotated.matrix(), IsApprox(Eigen::Matrix3d(rx * m * rx.transpose()), 1e-15, 1e-15));
}

TEST_CASE("axes in coordinate planes (tilted dynamics frames): derivatives equal differences and AutoDiff",
          "[dynamics][derivatives]") {
  // Axis-aligned joint placements, and every second joint's axis turned inside a coordinate plane: those joints get
  // InYZPlane/InZXPlane/InXYPlane frames (a permutation times a constant Rx(β)), as the NAO's 45° joints do.
  int tilted = 0;
  for (TreeShape shape : kTreeShapes) {
    kickdyn::test::RandomTreeOptions options;
    options.shape = shape;
    options.links = 11;
    options.with_mimic = true;
    options.axis_aligned = true;
    auto robot = kickdyn::test::randomTree(80 + static_cast<std::uint32_t>(shape), options);
    for (std::size_t j = 0; j < robot.joints.size(); j += 2) {
      const int k = static_cast<int>(j % 3);
      const double angle = 0.3 + 0.4 * static_cast<double>(j);
      robot.joints[j].axis = std::cos(angle) * Eigen::Vector3d::Unit((k + 1) % 3) +
                             std::sin(angle) * Eigen::Vector3d::Unit((k + 2) % 3);
    }
    for (const std::string root : {"link0", "link7"}) {
      INFO(robot.name << " rooted at " << root);
      const kickdyn::Model<double> model(robot, root, kickdyn::MimicHandling::Independent);
      for (Eigen::Index i = 1; i < model.numBodies(); ++i) {
        tilted += kickdyn::isTilted(model.dynamicsFrame(i).axis_in_parent) ? 1 : 0;
      }
      const auto motion = supportedMotion(model, 23);
      checkAgainstAutoDiff(robot, root, kickdyn::MimicHandling::Independent, motion, 1e-11);
      kickdyn::Workspace<double> workspace(model);
      kickdyn::ZmpDerivatives<double> derivatives(model);
      REQUIRE(kickdyn::computeZmpDerivatives(model, workspace, motion.q, motion.qd, motion.qdd,
                                             kickdyn::ZmpSettings<double>{}, derivatives) == Status::Ok);
      const auto fd_q = kickdyn::test::centralDifferenceJacobian(
          [&](const Eigen::VectorXd& x) { return wrenchAndZmp(model, x, motion.qd, motion.qdd); }, motion.q, 1e-5);
      CHECK(relativeError(analytic(derivatives).dq, fd_q) < 1e-7);
    }
  }
  CHECK(tilted >= 10);
}

TEST_CASE("NAO: analytic derivatives equal AutoDiff of the wrench pass", "[dynamics][derivatives][nao]") {
  const auto robot = kickdyn::nao::description(kickdyn::nao::Version::V5);
  for (kickdyn::MimicHandling mimic : {kickdyn::MimicHandling::Coupled, kickdyn::MimicHandling::Independent}) {
    for (const std::string root : {"l_sole", "r_sole"}) {
      INFO(root << (mimic == kickdyn::MimicHandling::Coupled ? " coupled" : " independent"));
      const kickdyn::Model<double> model(robot, root, mimic);
      for (std::uint32_t seed = 1; seed <= 2; ++seed) {
        const auto motion = supportedMotion(model, seed);
        checkAgainstAutoDiff(robot, root, mimic, motion, 1e-12);
      }
    }
  }
}
