// Model construction: merged fixed joints, re-rooting, mimic coupling, lookups; checked against kinematic invariants
// that do not depend on the root (mass, COM, relative link poses) and against the description itself.
#include <catch2/catch.hpp>

#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "support/approx.hpp"
#include "support/random_tree.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

using kickdyn::test::IsApprox;
using kickdyn::test::TreeShape;

namespace {

/// Poses of every link relative to link 0 computed straight from the description (rooted at link0): an independent
/// forward kinematics over the description's own parent→child direction.
std::map<std::string, Eigen::Isometry3d> descriptionPoses(const kickdyn::RobotDescription& robot,
                                                          const std::map<std::string, double>& angles) {
  std::map<std::string, Eigen::Isometry3d> pose{{robot.links[0].name, Eigen::Isometry3d::Identity()}};
  bool progress = true;
  while (progress) {
    progress = false;
    for (const auto& joint : robot.joints) {
      if (pose.count(joint.parent) && !pose.count(joint.child)) {
        Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
        if (joint.type == kickdyn::JointType::Revolute) {
          motion.linear() = Eigen::AngleAxisd(angles.at(joint.name), joint.axis.normalized()).toRotationMatrix();
        }
        pose[joint.child] = pose[joint.parent] * joint.parent_T_joint * motion;
        progress = true;
      }
    }
  }
  return pose;
}

/// Joint angles per joint name, mimic coupling applied.
std::map<std::string, double> jointAngles(const kickdyn::RobotDescription& robot, const Eigen::VectorXd& q,
                                          const kickdyn::Model<double>& model) {
  std::map<std::string, double> angles;
  for (const auto& joint : robot.joints) {
    if (joint.type != kickdyn::JointType::Revolute) {
      continue;
    }
    if (auto index = model.coordinateIndex(joint.name)) {
      angles[joint.name] = q(*index);
    }
  }
  for (const auto& joint : robot.joints) {
    if (joint.mimic && !model.coordinateIndex(joint.name)) {
      angles[joint.name] = joint.mimic->multiplier * angles.at(joint.mimic->joint) + joint.mimic->offset;
    }
  }
  return angles;
}

}  // namespace

TEST_CASE("re-rooted models agree with the description's own kinematics", "[model]") {
  for (TreeShape shape : {TreeShape::Chain, TreeShape::Star, TreeShape::Binary, TreeShape::Humanoid,
                          TreeShape::RandomRecursive}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      kickdyn::test::RandomTreeOptions options;
      options.shape = shape;
      options.links = 9;
      options.with_mimic = seed == 2;
      const auto robot = kickdyn::test::randomTree(seed, options);
      for (kickdyn::MimicHandling mimic : {kickdyn::MimicHandling::Coupled, kickdyn::MimicHandling::Independent}) {
        for (const auto& root : robot.links) {
          INFO(robot.name << " rooted at " << root.name);
          const kickdyn::Model<double> model(robot, root.name, mimic);
          kickdyn::Workspace<double> workspace(model);
          const auto motion = kickdyn::test::randomMotion(seed + 100, model.numCoordinates());
          REQUIRE(kickdyn::computeForwardKinematics(model, workspace, motion.q) == kickdyn::Status::Ok);
          const auto expected = descriptionPoses(robot, jointAngles(robot, motion.q, model));
          const Eigen::Isometry3d root_T_link0 = expected.at(root.name).inverse();
          // Every link's pose in the new root's frame, total mass and COM.
          Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
          for (const auto& link : robot.links) {
            const Eigen::Isometry3d root_T_link = root_T_link0 * expected.at(link.name);
            const auto pose = kickdyn::linkPose(model, workspace, model.requireLink(link.name));
            CHECK_THAT(pose.rotation, IsApprox(root_T_link.linear(), 1e-12));
            CHECK_THAT(pose.translation, IsApprox(root_T_link.translation(), 1e-12));
            first_moment += link.mass * (root_T_link * link.com);
          }
          CHECK(model.totalMass() == Approx(robot.totalMass()).epsilon(1e-14));
          CHECK_THAT(kickdyn::centerOfMass(model, workspace), IsApprox((first_moment / robot.totalMass()).eval(), 1e-12));
        }
      }
    }
  }
}

TEST_CASE("model structure: topological order, merged fixed joints, coordinates", "[model]") {
  kickdyn::test::RandomTreeOptions options;
  options.links = 12;
  options.fixed_probability = 0.3;
  options.with_mimic = true;
  const auto robot = kickdyn::test::randomTree(7, options);
  const auto revolute = robot.revoluteJointNames();
  const kickdyn::Model<double> coupled(robot, "link5", kickdyn::MimicHandling::Coupled);
  const kickdyn::Model<double> independent(robot, "link5", kickdyn::MimicHandling::Independent);
  CHECK(coupled.numJoints() == static_cast<Eigen::Index>(revolute.size()));
  CHECK(coupled.numBodies() == coupled.numJoints() + 1);
  CHECK(independent.numCoordinates() == static_cast<Eigen::Index>(revolute.size()));
  CHECK(coupled.numCoordinates() == independent.numCoordinates() - 1);
  for (Eigen::Index i = 1; i < coupled.numBodies(); ++i) {
    CHECK(coupled.body(i).parent < i);
  }
  for (Eigen::Index i = 0; i < independent.numCoordinates(); ++i) {
    CHECK(independent.coordinateName(i) == revolute[static_cast<std::size_t>(i)]);
    CHECK(independent.coordinateIndex(revolute[static_cast<std::size_t>(i)]) == i);
  }
  CHECK_FALSE(coupled.coordinateIndex(revolute.back()).has_value());
  CHECK(coupled.bodyOfJoint(revolute.back()).has_value());
  CHECK(coupled.body(*coupled.bodyOfJoint(revolute.back())).multiplier == -0.7);
  CHECK_FALSE(coupled.linkIndex("no_such_link").has_value());
  CHECK_THROWS_AS(kickdyn::Model<double>(robot, "no_such_link"), std::invalid_argument);
  CHECK_THROWS_WITH(kickdyn::Model<double>(robot, "no_such_link"), Catch::Contains("no_such_link"));
}

TEST_CASE("dynamics frames: same origins, axes, masses and inertias as the body frames", "[model]") {
  // The dynamics frames' own chain (parent_R_frame Rz(multiplier q + offset), parent_p_frame) against the body frames
  // of computeForwardKinematics: equal origins, z along ± the joint axis, equal sole-frame COM and inertia.
  for (bool axis_aligned : {false, true}) {
    for (TreeShape shape : {TreeShape::Chain, TreeShape::Binary, TreeShape::Humanoid, TreeShape::RandomRecursive}) {
      kickdyn::test::RandomTreeOptions options;
      options.shape = shape;
      options.links = 12;
      options.with_mimic = true;
      options.axis_aligned = axis_aligned;
      const auto robot = kickdyn::test::randomTree(31 + static_cast<std::uint32_t>(shape), options);
      INFO(robot.name << (axis_aligned ? " axis-aligned" : ""));
      const kickdyn::Model<double> model(robot, "link4");
      kickdyn::Workspace<double> workspace(model);
      const Eigen::VectorXd q = kickdyn::test::randomMotion(8, model.numCoordinates()).q;
      REQUIRE(kickdyn::computeForwardKinematics(model, workspace, q) == kickdyn::Status::Ok);
      std::vector<Eigen::Matrix3d> sole_R(static_cast<std::size_t>(model.numBodies()), Eigen::Matrix3d::Identity());
      std::vector<Eigen::Vector3d> sole_p(static_cast<std::size_t>(model.numBodies()), Eigen::Vector3d::Zero());
      std::vector<double> subtree_mass(static_cast<std::size_t>(model.numBodies()), 0.0);
      int aligned = 0;
      for (Eigen::Index i = 1; i < model.numBodies(); ++i) {
        const auto& frame = model.dynamicsFrame(i);
        const auto& body = model.body(i);
        const auto k = static_cast<std::size_t>(i);
        const auto parent = static_cast<std::size_t>(frame.parent);
        CHECK(frame.parent == body.parent);
        const double angle = frame.multiplier * q(frame.coordinate) + frame.offset;
        sole_R[k] = sole_R[parent] * frame.parent_R_frame *
                    Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        sole_p[k] = sole_p[parent] + sole_R[parent] * frame.parent_p_frame;
        const auto& state = workspace.bodies[k];
        const double sign = frame.multiplier / body.multiplier;
        CHECK(std::abs(sign) == 1.0);
        CHECK(frame.offset == sign * body.offset);
        CHECK_THAT(sole_p[k], IsApprox(state.sole_p_body, 1e-12));
        CHECK_THAT(Eigen::Vector3d(sole_R[k].col(2)), IsApprox(Eigen::Vector3d(sign * state.sole_R_body.col(2)), 1e-12));
        CHECK(frame.mass == body.mass);
        const Eigen::Vector3d com = state.sole_p_body + state.sole_R_body * body.com;
        CHECK_THAT(Eigen::Vector3d(sole_p[k] + sole_R[k] * frame.first_moment / std::max(frame.mass, 1e-300)),
                   IsApprox(frame.mass > 0 ? com : sole_p[k], 1e-12));
        const Eigen::Matrix3d about_com_sole =
            state.sole_R_body * body.inertia_about_com * state.sole_R_body.transpose();
        const Eigen::Vector3d c = frame.mass > 0 ? Eigen::Vector3d(frame.first_moment / frame.mass)
                                                 : Eigen::Vector3d::Zero();
        const Eigen::Matrix3d frame_about_com =
            frame.rotational_inertia.matrix() - frame.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
        CHECK_THAT(Eigen::Matrix3d(sole_R[k] * frame_about_com * sole_R[k].transpose()), IsApprox(about_com_sole, 1e-12));
        if (frame.axis_in_parent != kickdyn::AxisInParent::Oblique) {
          ++aligned;
          CHECK(frame.parent_R_frame.cwiseAbs().sum() == 3.0);
          CHECK(frame.parent_R_frame.minCoeff() == 0.0);
        }
      }
      for (Eigen::Index i = model.numBodies() - 1; i >= 1; --i) {
        const auto k = static_cast<std::size_t>(i);
        subtree_mass[k] += model.dynamicsFrame(i).mass;
        CHECK(model.dynamicsFrame(i).subtree_mass == Approx(subtree_mass[k]).epsilon(1e-14));
        subtree_mass[static_cast<std::size_t>(model.dynamicsFrame(i).parent)] += subtree_mass[k];
      }
      // Every joint of an axis-aligned tree gets a permutation frame; random axes give none.
      CHECK(aligned == (axis_aligned ? model.numJoints() : 0));
    }
  }
}

TEMPLATE_TEST_CASE("float models follow the double model", "[model]", float, double) {
  kickdyn::test::RandomTreeOptions options;
  options.shape = TreeShape::Humanoid;
  options.links = 13;
  const auto robot = kickdyn::test::randomTree(11, options);
  const kickdyn::Model<double> reference(robot, "link8");
  const kickdyn::Model<TestType> model(robot, "link8");
  kickdyn::Workspace<double> reference_workspace(reference);
  kickdyn::Workspace<TestType> workspace(model);
  const kickdyn::test::RandomMotion motion = kickdyn::test::randomMotion(3, model.numCoordinates());
  const Eigen::Matrix<TestType, Eigen::Dynamic, 1> q = motion.q.cast<TestType>();
  const Eigen::Matrix<TestType, Eigen::Dynamic, 1> qd = motion.qd.cast<TestType>();
  const Eigen::Matrix<TestType, Eigen::Dynamic, 1> qdd = motion.qdd.cast<TestType>();
  REQUIRE(kickdyn::computeForwardKinematics(reference, reference_workspace, motion.q, motion.qd, motion.qdd) ==
          kickdyn::Status::Ok);
  REQUIRE(kickdyn::computeForwardKinematics(model, workspace, q, qd, qdd) == kickdyn::Status::Ok);
  const TestType tol = kickdyn::test::epsilons<TestType>(2000);
  for (Eigen::Index i = 0; i < model.numBodies(); ++i) {
    const auto& a = workspace.bodies[static_cast<std::size_t>(i)];
    const auto& b = reference_workspace.bodies[static_cast<std::size_t>(i)];
    CHECK_THAT(a.sole_p_body, IsApprox(b.sole_p_body.template cast<TestType>().eval(), tol));
    CHECK_THAT(a.velocity, IsApprox(b.velocity.template cast<TestType>().eval(), tol, tol));
    CHECK_THAT(a.acceleration, IsApprox(b.acceleration.template cast<TestType>().eval(), tol * 10, tol * 10));
  }
}

TEST_CASE("per-cycle kinematics refuse bad inputs with a status", "[model]") {
  const auto robot = kickdyn::test::randomTree(5, {});
  const kickdyn::Model<double> model(robot, "link0");
  kickdyn::Workspace<double> workspace(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.numCoordinates());
  const Eigen::VectorXd wrong = Eigen::VectorXd::Zero(model.numCoordinates() + 1);
  CHECK(kickdyn::computeForwardKinematics(model, workspace, wrong) == kickdyn::Status::DimensionMismatch);
  CHECK(kickdyn::computeForwardKinematics(model, workspace, q, q, wrong) == kickdyn::Status::DimensionMismatch);
  q(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(kickdyn::computeForwardKinematics(model, workspace, q) == kickdyn::Status::InvalidInput);
}

TEST_CASE("velocities and accelerations are the time derivatives of the poses", "[model]") {
  kickdyn::test::RandomTreeOptions options;
  options.links = 10;
  options.with_mimic = true;
  const auto robot = kickdyn::test::randomTree(21, options);
  const kickdyn::Model<double> model(robot, "link3");
  kickdyn::Workspace<double> workspace(model);
  const auto motion = kickdyn::test::randomMotion(8, model.numCoordinates());
  auto at = [&](double t) {
    const Eigen::VectorXd q = motion.q + t * motion.qd + 0.5 * t * t * motion.qdd;
    const Eigen::VectorXd qd = motion.qd + t * motion.qdd;
    REQUIRE(kickdyn::computeForwardKinematics(model, workspace, q, qd, motion.qdd) == kickdyn::Status::Ok);
    return workspace.bodies;
  };
  const double h = 1e-5;
  const auto plus = at(h);
  const auto minus = at(-h);
  const auto now = at(0.0);
  for (std::size_t i = 1; i < now.size(); ++i) {
    // ω× = Ṙ Rᵀ; the body point at the origin moves with v_O.
    const Eigen::Matrix3d omega_cross = (plus[i].sole_R_body - minus[i].sole_R_body) / (2 * h) *
                                        now[i].sole_R_body.transpose();
    const Eigen::Vector3d omega(omega_cross(2, 1), omega_cross(0, 2), omega_cross(1, 0));
    CHECK_THAT(now[i].velocity.head<3>(), IsApprox(omega, 1e-6, 1e-6));
    const Eigen::Vector3d p_dot = (plus[i].sole_p_body - minus[i].sole_p_body) / (2 * h);
    const Eigen::Vector3d v_origin = p_dot - omega.cross(now[i].sole_p_body);
    CHECK_THAT(now[i].velocity.tail<3>(), IsApprox(v_origin, 1e-6, 1e-6));
    // The spatial acceleration is the rate of the spatial velocity (both about the fixed origin O).
    const Eigen::Matrix<double, 6, 1> a = (plus[i].velocity - minus[i].velocity) / (2 * h);
    CHECK_THAT(now[i].acceleration, IsApprox(a, 1e-5, 1e-6));
  }
}
