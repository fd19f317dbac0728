// The ground wrench and the ZMP against independent truth: a body-coordinate RNEA with 6×6 matrices, the rate of the
// total momentum computed from finite differences of body poses in time, and the static ZMP = COM projection.
#include <catch2/catch.hpp>

#include "kickdyn/dynamics/ground_wrench.hpp"
#include "kickdyn/dynamics/zmp.hpp"
#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "support/approx.hpp"
#include "support/random_tree.hpp"
#include "support/reference_rnea.hpp"

using kickdyn::Status;
using kickdyn::test::IsApprox;
using kickdyn::test::TreeShape;

namespace {

const TreeShape kShapes[] = {TreeShape::Chain, TreeShape::Star, TreeShape::Binary, TreeShape::Humanoid,
                             TreeShape::RandomRecursive};

kickdyn::RobotDescription treeFor(TreeShape shape, std::uint32_t seed, int links = 9) {
  kickdyn::test::RandomTreeOptions options;
  options.shape = shape;
  options.links = links;
  options.with_mimic = seed % 2 == 0;
  return kickdyn::test::randomTree(seed, options);
}

}  // namespace

TEST_CASE("ground wrench equals a body-coordinate RNEA", "[dynamics]") {
  const Eigen::Vector3d gravity(0.3, -0.2, -9.81);
  for (TreeShape shape : kShapes) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      const auto robot = treeFor(shape, seed);
      for (const std::string root : {"link0", "link4", "link8"}) {
        INFO(robot.name << " rooted at " << root);
        const kickdyn::Model<double> model(robot, root);
        kickdyn::Workspace<double> workspace(model);
        const auto motion = kickdyn::test::randomMotion(seed * 7, model.numCoordinates());
        kickdyn::GroundWrench<double> wrench;
        REQUIRE(kickdyn::computeGroundWrench(model, workspace, motion.q, motion.qd, motion.qdd, wrench, gravity) ==
                Status::Ok);
        const auto expected = kickdyn::test::referenceGroundWrench(model, motion.q, motion.qd, motion.qdd, gravity);
        CHECK_THAT(wrench.spatial(), IsApprox(expected, 1e-12, 1e-12));
      }
    }
  }
}

TEST_CASE("body-frame and dynamics-frame passes give the same ground wrench", "[dynamics]") {
  // computeGroundWrench runs the body-frame Newton–Euler pass, computeZmpDerivatives (both overloads) the
  // dynamics-frame derivative pass with its subtree sums: two algorithms that share only the Model.
  kickdyn::ZmpSettings<double> settings;
  settings.gravity = Eigen::Vector3d(-0.4, 0.25, -9.81);
  for (TreeShape shape : kShapes) {
    for (std::uint32_t seed = 11; seed <= 13; ++seed) {
      const auto robot = treeFor(shape, seed, 12);
      for (const std::string root : {"link0", "link7", "link11"}) {
        INFO(robot.name << " rooted at " << root);
        const kickdyn::Model<double> model(robot, root);
        kickdyn::Workspace<double> workspace(model);
        kickdyn::ZmpDerivatives<double> derivatives(model);
        const auto motion = kickdyn::test::randomMotion(seed * 5, model.numCoordinates());
        kickdyn::GroundWrench<double> wrench;
        REQUIRE(kickdyn::computeGroundWrench(model, workspace, motion.q, motion.qd, motion.qdd, wrench,
                                             settings.gravity) == Status::Ok);
        const Status status =
            kickdyn::computeZmpDerivatives(model, workspace, motion.q, motion.qd, motion.qdd, settings, derivatives);
        REQUIRE((status == Status::Ok || status == Status::NoGroundContact));
        CHECK_THAT(wrench.spatial(), IsApprox(derivatives.wrench.spatial(), 1e-12, 1e-12));
        kickdyn::ZmpOnlyDerivatives<double> zmp_only(model);
        CHECK(kickdyn::computeZmpDerivatives(model, workspace, motion.q, motion.qd, motion.qdd, settings, zmp_only) ==
              status);
        CHECK_THAT(wrench.spatial(), IsApprox(zmp_only.wrench.spatial(), 1e-12, 1e-12));
      }
    }
  }
}

TEST_CASE("ground wrench equals the rate of total momentum minus gravity", "[dynamics]") {
  // f = Σ m_i (c̈_i − g), τ = Σ (c_i × m_i (c̈_i − g) + dL_i/dt) with L_i = R Ī Rᵀ ω about each COM; c̈, ω and L̇ from
  // central differences of the body poses along q(t) = q + q̇ t + q̈ t²/2.
  const Eigen::Vector3d gravity(0.0, 0.0, -9.81);
  for (TreeShape shape : kShapes) {
    const auto robot = treeFor(shape, 3, 8);
    const kickdyn::Model<double> model(robot, "link5");
    kickdyn::Workspace<double> workspace(model);
    const auto motion = kickdyn::test::randomMotion(99, model.numCoordinates());
    auto poses = [&](double t) {
      const Eigen::VectorXd q = motion.q + t * motion.qd + 0.5 * t * t * motion.qdd;
      REQUIRE(kickdyn::computeForwardKinematics(model, workspace, q) == Status::Ok);
      return workspace.bodies;
    };
    const double h = 1e-4;
    const auto m2 = poses(-2 * h), m1 = poses(-h), p0 = poses(0), p1 = poses(h), p2 = poses(2 * h);
    auto omega = [&](const auto& before, const auto& now, const auto& after, std::size_t i) {
      const Eigen::Matrix3d w = (after[i].sole_R_body - before[i].sole_R_body) / (2 * h) * now[i].sole_R_body.transpose();
      return Eigen::Vector3d(w(2, 1), w(0, 2), w(1, 0));
    };
    Eigen::Vector3d force = model.rootInertia().mass * -gravity;
    Eigen::Vector3d moment = model.rootInertia().first_moment.cross(-gravity);
    for (std::size_t i = 1; i < p0.size(); ++i) {
      const auto& body = model.body(static_cast<Eigen::Index>(i));
      auto com = [&](const auto& state) { return Eigen::Vector3d(state[i].sole_p_body + state[i].sole_R_body * body.com); };
      const Eigen::Vector3d c = com(p0);
      const Eigen::Vector3d c_ddot = (com(p1) - 2 * c + com(m1)) / (h * h);
      auto angular_momentum = [&](const auto& before, const auto& now, const auto& after) {
        const Eigen::Matrix3d r = now[i].sole_R_body;
        return Eigen::Vector3d(r * body.inertia_about_com * r.transpose() * omega(before, now, after, i));
      };
      const Eigen::Vector3d l_dot = (angular_momentum(p0, p1, p2) - angular_momentum(m2, m1, p0)) / (2 * h);
      const Eigen::Vector3d f_i = body.mass * (c_ddot - gravity);
      force += f_i;
      moment += c.cross(f_i) + l_dot;
    }
    kickdyn::GroundWrench<double> wrench;
    REQUIRE(kickdyn::computeGroundWrench(model, workspace, motion.q, motion.qd, motion.qdd, wrench) == Status::Ok);
    INFO(robot.name);
    CHECK_THAT(wrench.force, IsApprox(force, 1e-4, 1e-5));
    CHECK_THAT(wrench.moment, IsApprox(moment, 1e-4, 1e-5));
  }
}

TEMPLATE_TEST_CASE("static ZMP is the ground projection of the COM", "[dynamics]", float, double) {
  const TestType tol = kickdyn::test::epsilons<TestType>(5000);
  for (TreeShape shape : kShapes) {
    const auto robot = treeFor(shape, 5, 10);
    const kickdyn::Model<TestType> model(robot, "link2");
    kickdyn::Workspace<TestType> workspace(model);
    const auto motion = kickdyn::test::randomMotion(17, model.numCoordinates());
    const Eigen::Matrix<TestType, Eigen::Dynamic, 1> q = motion.q.template cast<TestType>();
    const Eigen::Matrix<TestType, Eigen::Dynamic, 1> zero = Eigen::Matrix<TestType, Eigen::Dynamic, 1>::Zero(q.size());
    kickdyn::GroundWrench<TestType> wrench;
    Eigen::Matrix<TestType, 2, 1> zmp = Eigen::Matrix<TestType, 2, 1>::Zero();
    const Status status = kickdyn::computeZmp(model, workspace, q, zero, zero, kickdyn::ZmpSettings<TestType>{}, wrench, zmp);
    REQUIRE(status == Status::Ok);
    Eigen::Matrix<TestType, 3, 1> com = Eigen::Matrix<TestType, 3, 1>::Zero();
    REQUIRE(kickdyn::computeCenterOfMass(model, workspace, q, com) == Status::Ok);
    CHECK_THAT(zmp, IsApprox(com.template head<2>().eval(), tol));
    CHECK(wrench.force(2) == Approx(model.totalMass() * TestType(9.81)).epsilon(tol));
    CHECK(std::abs(wrench.force(0)) <= tol);
    CHECK(std::abs(wrench.moment(2)) <= tol);
  }
}

TEMPLATE_TEST_CASE("float wrench follows the double wrench", "[dynamics]", float, double) {
  const auto robot = treeFor(TreeShape::Humanoid, 9, 13);
  const kickdyn::Model<double> reference(robot, "link9");
  const kickdyn::Model<TestType> model(robot, "link9");
  kickdyn::Workspace<double> reference_workspace(reference);
  kickdyn::Workspace<TestType> workspace(model);
  const kickdyn::test::RandomMotion motion = kickdyn::test::randomMotion(4, model.numCoordinates(), 0.1);
  kickdyn::GroundWrench<double> expected;
  kickdyn::GroundWrench<TestType> wrench;
  REQUIRE(kickdyn::computeGroundWrench(reference, reference_workspace, motion.q, motion.qd, motion.qdd, expected) ==
          Status::Ok);
  const Eigen::Matrix<TestType, Eigen::Dynamic, 1> q = motion.q.template cast<TestType>();
  const Eigen::Matrix<TestType, Eigen::Dynamic, 1> qd = motion.qd.template cast<TestType>();
  const Eigen::Matrix<TestType, Eigen::Dynamic, 1> qdd = motion.qdd.template cast<TestType>();
  REQUIRE(kickdyn::computeGroundWrench(model, workspace, q, qd, qdd, wrench) == Status::Ok);
  const TestType tol = kickdyn::test::epsilons<TestType>(1e4);
  CHECK_THAT(wrench.spatial(), IsApprox(expected.spatial().template cast<TestType>().eval(), tol, tol));
}

TEST_CASE("no ZMP when the ground would have to pull", "[dynamics]") {
  const auto robot = treeFor(TreeShape::Chain, 1, 6);
  const kickdyn::Model<double> model(robot, "link0");
  kickdyn::Workspace<double> workspace(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.numCoordinates());
  kickdyn::GroundWrench<double> wrench;
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
  kickdyn::ZmpSettings<double> upside_down;
  upside_down.gravity = Eigen::Vector3d(0, 0, 9.81);
  CHECK(kickdyn::computeZmp(model, workspace, zero, zero, zero, upside_down, wrench, zmp) == Status::NoGroundContact);
  CHECK(wrench.force(2) == Approx(-model.totalMass() * 9.81));
  CHECK(std::isnan(zmp(0)));
  CHECK(std::isnan(zmp(1)));
  // The threshold is a fraction of the weight: at f_z = m g, a ratio just above 1 refuses, just below accepts.
  kickdyn::ZmpSettings<double> strict;
  strict.min_vertical_force_ratio = 1.0 + 1e-9;
  CHECK(kickdyn::computeZmp(model, workspace, zero, zero, zero, strict, wrench, zmp) == Status::NoGroundContact);
  strict.min_vertical_force_ratio = 1.0 - 1e-9;
  CHECK(kickdyn::computeZmp(model, workspace, zero, zero, zero, strict, wrench, zmp) == Status::Ok);
  CHECK(kickdyn::minimumVerticalForce(model, kickdyn::ZmpSettings<double>{}) == Approx(0.01 * model.totalMass() * 9.81));
}

TEST_CASE("ground wrench refuses bad inputs", "[dynamics]") {
  const auto robot = treeFor(TreeShape::Star, 2, 5);
  const kickdyn::Model<double> model(robot, "link1");
  kickdyn::Workspace<double> workspace(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.numCoordinates());
  const Eigen::VectorXd short_vector = Eigen::VectorXd::Zero(model.numCoordinates() - 1);
  kickdyn::GroundWrench<double> wrench;
  CHECK(kickdyn::computeGroundWrench(model, workspace, zero, short_vector, zero, wrench) == Status::DimensionMismatch);
  Eigen::VectorXd bad = zero;
  bad(0) = std::numeric_limits<double>::infinity();
  CHECK(kickdyn::computeGroundWrench(model, workspace, zero, zero, bad, wrench) == Status::InvalidInput);
  CHECK(kickdyn::computeGroundWrench(model, workspace, zero, zero, zero, wrench,
                                     Eigen::Vector3d(0, 0, std::numeric_limits<double>::quiet_NaN())) ==
        Status::InvalidInput);
}
