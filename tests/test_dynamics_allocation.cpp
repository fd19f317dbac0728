// Proof that the per-cycle kinematics and dynamics calls allocate nothing (operator new and Eigen's heap), in float
// and double, coupled and independent mimics. Its own executable: no_allocation.hpp must come first.
#include "support/no_allocation.hpp"

#include <catch2/catch.hpp>

#include "kickdyn/dynamics/ground_wrench.hpp"
#include "kickdyn/dynamics/zmp.hpp"
#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "support/random_tree.hpp"

TEMPLATE_TEST_CASE("kinematics and dynamics cycles do not allocate", "[dynamics][allocation]", float, double) {
  using Vector = Eigen::Matrix<TestType, Eigen::Dynamic, 1>;
  kickdyn::test::RandomTreeOptions options;
  options.shape = kickdyn::test::TreeShape::Humanoid;
  options.links = 14;
  options.with_mimic = true;
  const auto robot = kickdyn::test::randomTree(3, options);
  for (kickdyn::MimicHandling mimic : {kickdyn::MimicHandling::Coupled, kickdyn::MimicHandling::Independent}) {
    const kickdyn::Model<TestType> model(robot, "link10", mimic);
    kickdyn::Workspace<TestType> workspace(model);
    kickdyn::ZmpDerivatives<TestType> derivatives(model);
    kickdyn::ZmpOnlyDerivatives<TestType> zmp_derivatives(model);
    const auto motion = kickdyn::test::randomMotion(1, model.numCoordinates(), 0.1);
    const Vector q = motion.q.template cast<TestType>();
    const Vector qd = motion.qd.template cast<TestType>();
    const Vector qdd = motion.qdd.template cast<TestType>();
    const kickdyn::ZmpSettings<TestType> settings;
    const Eigen::Index other_link = model.requireLink("link0");
    kickdyn::GroundWrench<TestType> wrench;
    Eigen::Matrix<TestType, 2, 1> zmp = Eigen::Matrix<TestType, 2, 1>::Zero();
    Eigen::Matrix<TestType, 3, 1> com = Eigen::Matrix<TestType, 3, 1>::Zero();
    kickdyn::test::NoAllocationScope scope;
    CHECK(kickdyn::computeForwardKinematics(model, workspace, q) == kickdyn::Status::Ok);
    CHECK(kickdyn::computeForwardKinematics(model, workspace, q, qd, qdd) == kickdyn::Status::Ok);
    const auto pose = kickdyn::linkPose(model, workspace, other_link);
    CHECK(pose.translation.allFinite());
    CHECK(kickdyn::computeCenterOfMass(model, workspace, q, com) == kickdyn::Status::Ok);
    CHECK(kickdyn::computeGroundWrench(model, workspace, q, qd, qdd, wrench) == kickdyn::Status::Ok);
    const kickdyn::Status zmp_status = kickdyn::computeZmp(model, workspace, q, qd, qdd, settings, wrench, zmp);
    const kickdyn::Status derivative_status =
        kickdyn::computeZmpDerivatives(model, workspace, q, qd, qdd, settings, derivatives);
    CHECK(zmp_status == derivative_status);
    CHECK(kickdyn::computeZmpDerivatives(model, workspace, q, qd, qdd, settings, zmp_derivatives) == zmp_status);
    CHECK(scope.violations() == 0);
  }
}
