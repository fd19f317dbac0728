// URDF import (optional component kickdyn::urdf): every accepted feature, every refusal, and round trips.
#include <catch2/catch.hpp>

#include "kickdyn/robots/nao.hpp"
#include "kickdyn/urdf/urdf.hpp"
#include "support/approx.hpp"
#include "support/urdf_writer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

using kickdyn::JointDescription;
using kickdyn::JointType;
using kickdyn::LinkDescription;
using kickdyn::RobotDescription;
using kickdyn::test::IsApprox;

namespace {

/// R = Rz(yaw) Ry(pitch) Rx(roll), URDF's fixed-axis roll-pitch-yaw, built from elementary rotations.
Eigen::Matrix3d rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string robotWith(const std::string& body) { return "<robot name=\"probe\">\n" + body + "\n</robot>\n"; }

const std::string two_links = R"(<link name="base"/><link name="arm">
  <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>)";

const std::string unit_limits = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";

std::string withJoint(const std::string& type, const std::string& extra = "", const std::string& limit = unit_limits,
                      const std::string& axis = "0 0 1") {
  return robotWith(two_links + "<joint name=\"j\" type=\"" + type +
                   "\"><parent link=\"base\"/><child link=\"arm\"/><axis xyz=\"" + axis + "\"/>" + limit + extra +
                   "</joint>");
}

std::string withInertial(const std::string& inertial) {
  return robotWith("<link name=\"base\"/><link name=\"arm\"><inertial>" + inertial +
                   "</inertial></link><joint name=\"j\" type=\"fixed\"><parent link=\"base\"/>"
                   "<child link=\"arm\"/></joint>");
}

Eigen::Quaterniond randomRotation(std::mt19937& generator) {
  std::normal_distribution<double> normal;
  return Eigen::Quaterniond(normal(generator), normal(generator), normal(generator), normal(generator)).normalized();
}

/// <mass> and an <inertia> with iyy = 1 and ixz = iyz = 0.
std::string massAndInertia(const std::string& mass, const std::string& ixx, const std::string& ixy,
                           const std::string& izz) {
  return "<mass value=\"" + mass + "\"/><inertia ixx=\"" + ixx + "\" ixy=\"" + ixy +
         "\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"" + izz + "\"/>";
}

void requireRefusal(const std::string& xml, const std::string& fragment) {
  INFO(xml);
  try {
    kickdyn::urdf::parseString(xml);
    FAIL("accepted, expected a refusal containing: " + fragment);
  } catch (const std::invalid_argument& error) {
    CHECK_THAT(error.what(), Catch::Contains(fragment));
  }
}

void requireEqual(const RobotDescription& a, const RobotDescription& b, double tolerance) {
  CHECK(a.name == b.name);
  REQUIRE(a.links.size() == b.links.size());
  for (std::size_t i = 0; i < a.links.size(); ++i) {
    const LinkDescription& x = a.links[i];
    const LinkDescription& y = b.links[i];
    INFO("link " << x.name);
    CHECK(x.name == y.name);
    CHECK(std::abs(x.mass - y.mass) <= tolerance);
    CHECK_THAT(x.com, IsApprox(y.com, tolerance));
    CHECK_THAT(x.inertia_about_com, IsApprox(y.inertia_about_com, tolerance));
  }
  REQUIRE(a.joints.size() == b.joints.size());
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    const JointDescription& x = a.joints[j];
    const JointDescription& y = b.joints[j];
    INFO("joint " << x.name);
    CHECK(x.name == y.name);
    CHECK(x.type == y.type);
    CHECK(x.parent == y.parent);
    CHECK(x.child == y.child);
    CHECK_THAT(x.parent_T_joint.matrix(), IsApprox(y.parent_T_joint.matrix(), tolerance));
    if (x.type == JointType::Revolute) {
      CHECK_THAT(x.axis, IsApprox(y.axis, tolerance));
      for (const auto& [u, v] : {std::pair{x.lower, y.lower}, std::pair{x.upper, y.upper},
                                 std::pair{x.velocity_limit, y.velocity_limit},
                                 std::pair{x.effort_limit, y.effort_limit}}) {
        CHECK((u == v || std::abs(u - v) <= tolerance));
      }
    }
    REQUIRE(x.mimic.has_value() == y.mimic.has_value());
    if (x.mimic) {
      CHECK(x.mimic->joint == y.mimic->joint);
      CHECK(std::abs(x.mimic->multiplier - y.mimic->multiplier) <= tolerance);
      CHECK(std::abs(x.mimic->offset - y.mimic->offset) <= tolerance);
    }
  }
}

}  // namespace

TEST_CASE("URDF import reads joints, origins, axes, limits, mimics and keeps document order", "[urdf]") {
  const std::string xml = robotWith(R"(
  <link name="root"/>
  <link name="upper">
    <visual><origin xyz="nan 0 0"/><geometry><mesh filename="package://missing/upper.dae"/></geometry>
      <material name="odd"/></visual>
    <collision><geometry><box size="not numbers"/></geometry></collision>
    <inertial><origin xyz="0.1 0.2 0.3"/><mass value="2.5"/>
      <inertia ixx="0.04" ixy="0.001" ixz="-0.002" iyy="0.05" iyz="0.003" izz="0.06"/></inertial>
  </link>
  <link name="lower"/>
  <link name="tip"/>
  <link name="follower"/>
  <link name="default_follower"/>
  <joint name="zeta" type="revolute">
    <parent link="root"/><child link="upper"/>
    <origin xyz="1 2 3" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0 1 -1"/>
    <limit lower="-1.5" upper="0.5" effort="3.5" velocity="4.25"/>
  </joint>
  <joint name="alpha" type="continuous">
    <parent link="upper"/><child link="lower"/>
    <axis xyz="2 0 0"/>
    <limit effort="1.25" velocity="7"/>
  </joint>
  <joint name="mu" type="fixed">
    <parent link="lower"/><child link="tip"/><origin xyz="0 0 -0.045"/>
  </joint>
  <joint name="beta" type="revolute">
    <parent link="root"/><child link="follower"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="zeta" multiplier="-2" offset="0.25"/>
  </joint>
  <joint name="gamma" type="continuous">
    <parent link="root"/><child link="default_follower"/>
    <mimic joint="alpha"/>
  </joint>)");
  const RobotDescription robot = kickdyn::urdf::parseString(xml);
  CHECK(robot.name == "probe");
  REQUIRE(robot.links.size() == 6);
  CHECK(robot.links[0].name == "root");
  CHECK(robot.links[1].name == "upper");
  CHECK(robot.links[5].name == "default_follower");
  REQUIRE(robot.joints.size() == 5);
  CHECK(robot.revoluteJointNames() == std::vector<std::string>{"zeta", "alpha", "beta", "gamma"});

  const JointDescription& zeta = robot.joints[0];
  CHECK(zeta.type == JointType::Revolute);
  CHECK(zeta.parent == "root");
  CHECK(zeta.child == "upper");
  CHECK_THAT(zeta.parent_T_joint.translation(), IsApprox(Eigen::Vector3d(1.0, 2.0, 3.0), 1e-15));
  CHECK_THAT(zeta.parent_T_joint.linear(), IsApprox(rpy(0.1, -0.2, 0.3), 1e-15));
  CHECK_THAT(zeta.axis, IsApprox(Eigen::Vector3d(0.0, 1.0, -1.0) / std::sqrt(2.0), 1e-15));
  CHECK(zeta.lower == -1.5);
  CHECK(zeta.upper == 0.5);
  CHECK(zeta.effort_limit == 3.5);
  CHECK(zeta.velocity_limit == 4.25);
  CHECK_FALSE(zeta.mimic.has_value());

  const JointDescription& alpha = robot.joints[1];
  CHECK(alpha.name == "alpha");
  CHECK(alpha.type == JointType::Revolute);
  CHECK(alpha.lower == -std::numeric_limits<double>::infinity());
  CHECK(alpha.upper == std::numeric_limits<double>::infinity());
  CHECK(alpha.effort_limit == 1.25);
  CHECK(alpha.velocity_limit == 7.0);
  CHECK_THAT(alpha.axis, IsApprox(Eigen::Vector3d::UnitX(), 0.0));
  CHECK(alpha.parent_T_joint.matrix() == Eigen::Matrix4d::Identity());

  const JointDescription& mu = robot.joints[2];
  CHECK(mu.type == JointType::Fixed);
  CHECK_THAT(mu.parent_T_joint.translation(), IsApprox(Eigen::Vector3d(0.0, 0.0, -0.045), 0.0));

  const JointDescription& beta = robot.joints[3];
  REQUIRE(beta.mimic.has_value());
  CHECK(beta.mimic->joint == "zeta");
  CHECK(beta.mimic->multiplier == -2.0);
  CHECK(beta.mimic->offset == 0.25);
  CHECK_THAT(beta.axis, IsApprox(Eigen::Vector3d::UnitX(), 0.0));  // URDF's default axis

  const JointDescription& gamma = robot.joints[4];
  REQUIRE(gamma.mimic.has_value());
  CHECK(gamma.mimic->joint == "alpha");
  CHECK(gamma.mimic->multiplier == 1.0);
  CHECK(gamma.mimic->offset == 0.0);
  CHECK(gamma.velocity_limit == std::numeric_limits<double>::infinity());
  CHECK(gamma.effort_limit == std::numeric_limits<double>::infinity());

  const LinkDescription& upper = robot.links[1];
  CHECK(upper.mass == 2.5);
  CHECK_THAT(upper.com, IsApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-16));
  Eigen::Matrix3d inertia;
  inertia << 0.04, 0.001, -0.002, 0.001, 0.05, 0.003, -0.002, 0.003, 0.06;
  CHECK_THAT(upper.inertia_about_com, IsApprox(inertia, 1e-17));
}

TEST_CASE("URDF links without <inertial> are massless", "[urdf]") {
  const RobotDescription robot = kickdyn::urdf::parseString(withJoint("fixed"));
  CHECK(robot.findLink("base")->mass == 0.0);
  CHECK(robot.findLink("base")->com == Eigen::Vector3d::Zero());
  CHECK(robot.findLink("base")->inertia_about_com == Eigen::Matrix3d::Zero());
  CHECK(robot.totalMass() == 1.0);
}

TEST_CASE("URDF inertials with an origin rotation are rotated into the link frame", "[urdf]") {
  SECTION("a quarter turn about z swaps the x and y moments") {
    const RobotDescription robot = kickdyn::urdf::parseString(
        withInertial(R"(<origin xyz="0.01 0 0" rpy="0 0 1.5707963267948966"/><mass value="0.5"/>
                        <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003"/>)"));
    const Eigen::Matrix3d expected = Eigen::Vector3d(0.002, 0.001, 0.003).asDiagonal();
    CHECK_THAT(robot.findLink("arm")->inertia_about_com, IsApprox(expected, 1e-18));
    CHECK_THAT(robot.findLink("arm")->com, IsApprox(Eigen::Vector3d(0.01, 0.0, 0.0), 0.0));
  }
  SECTION("a general roll-pitch-yaw gives R I Rᵀ") {
    const RobotDescription robot = kickdyn::urdf::parseString(
        withInertial(R"(<origin xyz="0.01 -0.02 0.03" rpy="0.3 -0.2 0.7"/><mass value="0.5"/>
                        <inertia ixx="0.004" ixy="0.0005" ixz="-0.0003" iyy="0.005" iyz="0.0002" izz="0.006"/>)"));
    Eigen::Matrix3d inertial_frame;
    inertial_frame << 0.004, 0.0005, -0.0003, 0.0005, 0.005, 0.0002, -0.0003, 0.0002, 0.006;
    const Eigen::Matrix3d r = rpy(0.3, -0.2, 0.7);
    const Eigen::Matrix3d expected = r * inertial_frame * r.transpose();
    CHECK_THAT(robot.findLink("arm")->inertia_about_com, IsApprox(expected, 1e-17));
    // Rotation keeps the principal moments.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> a(robot.findLink("arm")->inertia_about_com);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> b(inertial_frame);
    CHECK_THAT(a.eigenvalues(), IsApprox(b.eigenvalues(), 1e-17));
  }
}

TEST_CASE("URDF import refuses bad input with a clear message", "[urdf]") {
  SECTION("malformed XML") {
    requireRefusal("<robot name=\"x\"><link name=\"a\"></robot>", "malformed XML at line 1");
    requireRefusal("", "malformed XML: Error document empty");
    requireRefusal("<robot name=\"x\"><link name=\"a\"/>\n<joint name=\"j\" type=\"fixed\"", "malformed XML at line 2");
  }
  SECTION("not a robot") { requireRefusal("<model name=\"x\"/>", "root element is <model>, not <robot>"); }
  SECTION("no links") { requireRefusal(robotWith(""), "no <link>"); }
  SECTION("missing links") {
    requireRefusal(robotWith("<link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/>"
                             "<child link=\"ghost\"/></joint>"),
                   "joint 'j' names child link 'ghost', which is not defined");
    requireRefusal(robotWith("<link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent link=\"ghost\"/>"
                             "<child link=\"a\"/></joint>"),
                   "joint 'j' names parent link 'ghost', which is not defined");
    requireRefusal(robotWith("<link name=\"a\"/><joint name=\"j\" type=\"fixed\"><child link=\"a\"/></joint>"),
                   "joint 'j' has no <parent link=");
  }
  SECTION("duplicates and names") {
    requireRefusal(robotWith("<link name=\"a\"/><link name=\"a\"/>"), "link 'a' is defined twice");
    requireRefusal(robotWith("<link/>"), "a <link> has no name");
  }
  SECTION("unsupported joint types") {
    for (const std::string type : {"prismatic", "floating", "planar"}) {
      requireRefusal(withJoint(type),
                     "joint 'j' has type '" + type + "', which kickdyn does not support (only revolute, continuous");
    }
    requireRefusal(withJoint("hinge"), "joint 'j' has unknown type 'hinge'");
  }
  SECTION("zero or negative mass") {
    requireRefusal(withInertial(massAndInertia("0", "1", "0", "1")),
                   "link 'arm' has an <inertial> with mass 0 kg (must be positive");
    requireRefusal(withInertial(massAndInertia("-2", "1", "0", "1")),
                   "link 'arm' has an <inertial> with mass -2 kg");
  }
  SECTION("inertia not positive definite") {
    requireRefusal(withInertial(massAndInertia("1", "1", "0", "0")),
                   "link 'arm' has an inertia that is not positive definite");
    requireRefusal(withInertial(massAndInertia("1", "1", "2", "1")),
                   "link 'arm' has an inertia that is not positive definite");
  }
  SECTION("positive definite but not physical (triangle inequality)") {
    requireRefusal(withInertial(massAndInertia("1", "1", "0", "3")),
                   "link 'arm' has an inertia that is not physical");
  }
  SECTION("non-finite numbers") {
    requireRefusal(withJoint("revolute", "<origin xyz=\"0 nan 0\"/>"),
                   "joint 'j': <origin xyz=\"0 nan 0\"> holds a non-finite number");
    requireRefusal(withInertial(massAndInertia("inf", "1", "0", "1")),
                   "link 'arm': <mass value=\"inf\"> holds a non-finite number");
    requireRefusal(withInertial(massAndInertia("1", "1e999", "0", "1")),
                   "link 'arm': <inertia ixx=\"1e999\"> holds a non-finite number");
    requireRefusal(withJoint("revolute", "", "<limit lower=\"-INF\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"),
                   "joint 'j': <limit lower=\"-INF\"> holds a non-finite number");
  }
  SECTION("refusals urdfdom or validate() report") {
    requireRefusal(withJoint("revolute", "", ""), "urdfdom refused the model");  // revolute needs <limit>
    requireRefusal(withJoint("revolute", "<mimic joint=\"nowhere\"/>"), "mimics 'nowhere'");
    requireRefusal(withJoint("revolute", "", unit_limits, "0 0 0"), "joint 'j' has an axis of zero length");
    requireRefusal(withJoint("revolute", "", "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>"),
                   "joint 'j' has lower limit > upper limit");
    requireRefusal(robotWith("<link name=\"a\"/><link name=\"b\"/>"), "urdfdom refused the model");
  }
}

TEST_CASE("URDF files: read, or refused naming the file", "[urdf]") {
  const std::filesystem::path directory = std::filesystem::temp_directory_path();
  const std::filesystem::path good = directory / "kickdyn_test_urdf_good.urdf";
  const std::filesystem::path bad = directory / "kickdyn_test_urdf_bad.urdf";
  std::ofstream(good) << withJoint("revolute");
  std::ofstream(bad) << withJoint("prismatic");
  CHECK(kickdyn::urdf::parseFile(good.string()).revoluteJointNames() == std::vector<std::string>{"j"});
  CHECK_THROWS_WITH(kickdyn::urdf::parseFile(bad.string()),
                    Catch::StartsWith("kickdyn::urdf: file '" + bad.string() + "': joint 'j' has type 'prismatic'"));
  CHECK_THROWS_AS(kickdyn::urdf::parseFile(bad.string()), std::invalid_argument);
  const std::string missing = (directory / "kickdyn_test_urdf_missing.urdf").string();
  CHECK_THROWS_WITH(kickdyn::urdf::parseFile(missing),
                    Catch::Contains("cannot read file '" + missing + "' (no such file)"));
  CHECK_THROWS_WITH(kickdyn::urdf::parseFile(directory.string()), Catch::Contains("(not a regular file)"));
  std::filesystem::remove(good);
  std::filesystem::remove(bad);
}

TEST_CASE("the NAO description survives a round trip through URDF text", "[urdf][nao]") {
  for (const auto version : {kickdyn::nao::Version::V5, kickdyn::nao::Version::V6}) {
    const RobotDescription nao = kickdyn::nao::description(version);
    const RobotDescription parsed = kickdyn::urdf::parseString(kickdyn::test::toUrdf(nao));
    requireEqual(parsed, nao, 1e-12);
    CHECK(parsed.totalMass() == Approx(nao.totalMass()).margin(1e-12));
  }
}

TEST_CASE("a randomly rotated chain survives a round trip through URDF text", "[urdf]") {
  std::mt19937 generator(20140705);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  RobotDescription robot;
  robot.name = "random chain";
  for (int i = 0; i < 8; ++i) {
    LinkDescription link;
    link.name = "body" + std::to_string(i);
    if (i % 3 != 2) {
      link.mass = 1.0 + uniform(generator) * 0.5;
      link.com = Eigen::Vector3d(uniform(generator), uniform(generator), uniform(generator)) * 0.1;
      const Eigen::Matrix3d r = randomRotation(generator).toRotationMatrix();
      const Eigen::Vector3d moments(0.02 + 0.01 * uniform(generator), 0.025 + 0.01 * uniform(generator),
                                    0.03 + 0.01 * uniform(generator));
      link.inertia_about_com = r * moments.asDiagonal() * r.transpose();
      link.inertia_about_com = (0.5 * (link.inertia_about_com + link.inertia_about_com.transpose())).eval();
    }
    robot.links.push_back(link);
  }
  for (int i = 1; i < 8; ++i) {
    JointDescription joint;
    joint.name = "joint" + std::to_string(i);
    joint.parent = "body" + std::to_string(i / 2);  // a binary tree
    joint.child = "body" + std::to_string(i);
    joint.parent_T_joint = Eigen::Translation3d(uniform(generator), uniform(generator), uniform(generator)) *
                           randomRotation(generator);
    joint.axis = Eigen::Vector3d(uniform(generator), uniform(generator), uniform(generator)).normalized();
    joint.type = i == 5 ? JointType::Fixed : JointType::Revolute;
    if (i != 3) {
      joint.lower = -1.0 - uniform(generator) * 0.5;
      joint.upper = 1.0 + uniform(generator) * 0.5;
      joint.velocity_limit = 5.0;
      joint.effort_limit = 2.0;
    }
    if (i == 6) {
      joint.mimic = kickdyn::MimicDescription{"joint1", -0.75, 0.125};
    }
    robot.joints.push_back(joint);
  }
  REQUIRE_NOTHROW(robot.validate());
  requireEqual(kickdyn::urdf::parseString(kickdyn::test::toUrdf(robot)), robot, 1e-12);
}
