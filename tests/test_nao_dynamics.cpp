// The NAO's balance quantities: left/right mirror symmetry of the wrench, the ZMP and its derivatives; sole-rooted
// versus torso-rooted kinematics; the coupled HipYawPitch.
#include <catch2/catch.hpp>

#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/robots/nao.hpp"
#include "support/approx.hpp"

#include <random>

using kickdyn::Status;
using kickdyn::test::IsApprox;

namespace {

/// The right-side name of a left-side joint (and the head joints unchanged).
std::string mirroredJoint(const std::string& name) {
  if (name[0] == 'L') {
    return "R" + name.substr(1);
  }
  if (name[0] == 'R') {
    return "L" + name.substr(1);
  }
  return name;
}

/// Angle sign of the mirrored motion: pitch axes (+y, and HipYawPitch) keep it, roll (x) and yaw (z) axes flip it.
double mirrorSign(const std::string& name) {
  return name.find("Pitch") != std::string::npos ? 1.0 : -1.0;
}

}  // namespace

TEST_CASE("NAO: right-support tree mirrors the left-support tree", "[dynamics][nao]") {
  for (auto version : {kickdyn::nao::Version::V5, kickdyn::nao::Version::V6}) {
    // The NAO's centre links (torso, neck, head) carry small inertia products Ixy, Iyz from the manufacturer's data,
    // which break the mirror symmetry at the 1e-4 level; zero them so that the check is exact.
    auto robot = kickdyn::nao::description(version);
    for (auto& link : robot.links) {
      if (link.name[0] != 'L' && link.name[0] != 'R' && link.name[0] != 'l' && link.name[0] != 'r') {
        link.com.y() = 0.0;
        link.inertia_about_com(0, 1) = link.inertia_about_com(1, 0) = 0.0;
        link.inertia_about_com(1, 2) = link.inertia_about_com(2, 1) = 0.0;
      }
    }
    const kickdyn::Model<double> left(robot, "l_sole", kickdyn::MimicHandling::Independent);
    const kickdyn::Model<double> right(robot, "r_sole", kickdyn::MimicHandling::Independent);
    REQUIRE(left.numCoordinates() == 24);
    kickdyn::Workspace<double> left_workspace(left), right_workspace(right);
    kickdyn::ZmpDerivatives<double> dl(left), dr(right);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::Index n = left.numCoordinates();
      Eigen::VectorXd q(n), qd(n), qdd(n), mq(n), mqd(n), mqdd(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        q(i) = 0.4 * uniform(rng);
        qd(i) = 2.0 * uniform(rng);
        qdd(i) = 20.0 * uniform(rng);
      }
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::string& name = left.coordinateName(i);
        const Eigen::Index j = *right.coordinateIndex(mirroredJoint(name));
        const double s = mirrorSign(name);
        mq(j) = s * q(i);
        mqd(j) = s * qd(i);
        mqdd(j) = s * qdd(i);
      }
      const Status sl = kickdyn::computeZmpDerivatives(left, left_workspace, q, qd, qdd, {}, dl);
      const Status sr = kickdyn::computeZmpDerivatives(right, right_workspace, mq, mqd, mqdd, {}, dr);
      REQUIRE(sl == Status::Ok);
      REQUIRE(sr == Status::Ok);
      const Eigen::Vector3d flip_force(1, -1, 1), flip_moment(-1, 1, -1);
      CHECK_THAT(dr.wrench.force, IsApprox(dl.wrench.force.cwiseProduct(flip_force).eval(), 1e-10, 1e-12));
      CHECK_THAT(dr.wrench.moment, IsApprox(dl.wrench.moment.cwiseProduct(flip_moment).eval(), 1e-10, 1e-12));
      CHECK_THAT(dr.zmp, IsApprox(Eigen::Vector2d(dl.zmp(0), -dl.zmp(1)), 1e-12));
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::string& name = left.coordinateName(i);
        const Eigen::Index j = *right.coordinateIndex(mirroredJoint(name));
        const Eigen::Vector2d flip(mirrorSign(name), -mirrorSign(name));
        INFO(name);
        CHECK_THAT(Eigen::Vector2d(dr.dzmp_dq.col(j)), IsApprox(Eigen::Vector2d(dl.dzmp_dq.col(i).cwiseProduct(flip)), 1e-11));
        CHECK_THAT(Eigen::Vector2d(dr.dzmp_dqd.col(j)), IsApprox(Eigen::Vector2d(dl.dzmp_dqd.col(i).cwiseProduct(flip)), 1e-11));
        CHECK_THAT(Eigen::Vector2d(dr.dzmp_dqdd.col(j)), IsApprox(Eigen::Vector2d(dl.dzmp_dqdd.col(i).cwiseProduct(flip)), 1e-11));
      }
    }
  }
}

TEST_CASE("NAO: sole-rooted and torso-rooted trees agree", "[dynamics][nao]") {
  const auto robot = kickdyn::nao::description(kickdyn::nao::Version::V5);
  const kickdyn::Model<double> torso(robot, "torso");
  const kickdyn::Model<double> sole(robot, "l_sole");
  kickdyn::Workspace<double> torso_workspace(torso), sole_workspace(sole);
  CHECK(sole.totalMass() == Approx(robot.totalMass()).epsilon(1e-15));
  CHECK(sole.numCoordinates() == 23);
  CHECK_FALSE(sole.coordinateIndex("RHipYawPitch").has_value());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(sole.numCoordinates());
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      q(i) = uniform(rng);
    }
    REQUIRE(kickdyn::computeForwardKinematics(torso, torso_workspace, q) == Status::Ok);
    REQUIRE(kickdyn::computeForwardKinematics(sole, sole_workspace, q) == Status::Ok);
    const auto torso_X_lsole = kickdyn::linkPose(torso, torso_workspace, torso.requireLink("l_sole"));
    const auto torso_X_rsole = kickdyn::linkPose(torso, torso_workspace, torso.requireLink("r_sole"));
    const auto lsole_X_rsole = kickdyn::linkPose(sole, sole_workspace, sole.requireLink("r_sole"));
    const auto expected = torso_X_lsole.inverse() * torso_X_rsole;
    CHECK_THAT(lsole_X_rsole.rotation, IsApprox(expected.rotation, 1e-14));
    CHECK_THAT(lsole_X_rsole.translation, IsApprox(expected.translation, 1e-14));
    const Eigen::Vector3d com_in_sole =
        torso_X_lsole.inverse().applyToPoint(kickdyn::centerOfMass(torso, torso_workspace));
    CHECK_THAT(kickdyn::centerOfMass(sole, sole_workspace), IsApprox(com_in_sole, 1e-14));
  }
}
