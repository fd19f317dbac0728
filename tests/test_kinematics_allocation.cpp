// Proof that the leg IK, the COM Jacobian and the COM IK allocate nothing per call (operator new and Eigen's heap),
// in float and double. Its own executable: no_allocation.hpp must come first.
#include "support/no_allocation.hpp"

#include <catch2/catch.hpp>

#include "kickdyn/kinematics/com_ik.hpp"
#include "kickdyn/kinematics/com_jacobian.hpp"
#include "kickdyn/kinematics/nao_leg_ik.hpp"
#include "kickdyn/robots/nao.hpp"

TEMPLATE_TEST_CASE("NAO kinematics cycles do not allocate", "[kinematics][allocation]", float, double) {
  using Vector = Eigen::Matrix<TestType, Eigen::Dynamic, 1>;
  const auto description = kickdyn::nao::description(kickdyn::nao::Version::V5);
  const kickdyn::Model<TestType> model(description, "l_sole");
  kickdyn::Workspace<TestType> workspace(model);
  kickdyn::CenterOfMassJacobian<TestType> com_jacobian(model);
  kickdyn::nao::ComIk<TestType> com_ik(description, model);
  kickdyn::nao::ComIkSettings<TestType> heading_settings;
  heading_settings.kick_heading_task = true;
  kickdyn::nao::ComIk<TestType> heading_ik(description, model, heading_settings);
  const kickdyn::nao::LegIk<TestType> leg(description, kickdyn::nao::Side::Right);
  Vector q = Vector::Zero(model.numCoordinates());
  for (const char* side : {"L", "R"}) {
    q(*model.coordinateIndex(std::string(side) + "HipPitch")) = TestType(-0.4);
    q(*model.coordinateIndex(std::string(side) + "KneePitch")) = TestType(0.8);
    q(*model.coordinateIndex(std::string(side) + "AnklePitch")) = TestType(-0.4);
  }
  REQUIRE(kickdyn::computeForwardKinematics(model, workspace, q) == kickdyn::Status::Ok);
  kickdyn::nao::ComIkDemand<TestType> demand;
  demand.com = kickdyn::centerOfMass(model, workspace);
  demand.com.y() = TestType(-0.01);
  demand.sole_X_kick_sole = kickdyn::linkPose(model, workspace, model.requireLink("r_sole"));
  demand.sole_X_kick_sole.translation.z() = TestType(0.02);
  kickdyn::PluckerTransform<TestType> torso_X_sole;
  torso_X_sole.translation << TestType(0.01), TestType(-0.05), TestType(-0.3);
  kickdyn::nao::LegAngles<TestType> angles;
  kickdyn::nao::ComIkResult<TestType> result;
  Vector q_heading = q;

  kickdyn::test::NoAllocationScope scope;
  CHECK(leg.solve(torso_X_sole, angles) == kickdyn::Status::Ok);
  CHECK(leg.solve(torso_X_sole, TestType(0.1), angles) == kickdyn::Status::Ok);
  torso_X_sole.translation.z() = TestType(-0.5);
  CHECK(leg.solve(torso_X_sole, angles) == kickdyn::Status::Unreachable);
  CHECK(kickdyn::computeCenterOfMassJacobian(model, workspace, q, com_jacobian) == kickdyn::Status::Ok);
  CHECK(com_ik.solve(model, workspace, demand, q, result) == kickdyn::Status::Ok);
  CHECK(heading_ik.solve(model, workspace, demand, q_heading, result) == kickdyn::Status::Ok);
  CHECK(result.iterations > 0);  // the heading task's Jacobian row was built
  demand.com.x() = TestType(0.3);  // unreachable: runs the whole iteration bound with the limits active
  CHECK(com_ik.solve(model, workspace, demand, q, result) != kickdyn::Status::Ok);
  CHECK(scope.violations() == 0);
}
