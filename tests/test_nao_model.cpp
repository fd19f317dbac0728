// NAO model: the description against the facts' tables, its mirror symmetry, sole frames, feet, IMU and timing.
#include <catch2/catch.hpp>

#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/robots/nao.hpp"
#include "support/approx.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

using kickdyn::JointDescription;
using kickdyn::JointType;
using kickdyn::LinkDescription;
using kickdyn::RobotDescription;
using kickdyn::nao::Side;
using kickdyn::nao::Version;
using kickdyn::test::IsApprox;

namespace {

const std::vector<std::string> expected_joint_names = {
    "HeadYaw",        "HeadPitch",     "LShoulderPitch", "LShoulderRoll", "LElbowYaw",   "LElbowRoll",
    "LWristYaw",      "RShoulderPitch", "RShoulderRoll", "RElbowYaw",     "RElbowRoll",  "RWristYaw",
    "LHipYawPitch",   "LHipRoll",      "LHipPitch",      "LKneePitch",    "LAnklePitch", "LAnkleRoll",
    "RHipYawPitch",   "RHipRoll",      "RHipPitch",      "RKneePitch",    "RAnklePitch", "RAnkleRoll"};

const Eigen::Matrix3d mirror = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();

std::string rightName(const std::string& left) {
  return left.rfind("l_", 0) == 0 ? "r_" + left.substr(2) : "R" + left.substr(1);
}

bool isLeft(const std::string& name) { return name.rfind("l_", 0) == 0 || name[0] == 'L'; }

/// Poses of every link in the root frame for the given joint angles (missing angles are zero): a plain
/// parent-to-child composition, independent of the library's kinematics.
std::map<std::string, Eigen::Isometry3d> linkPoses(const RobotDescription& robot,
                                                   const std::map<std::string, double>& angles) {
  std::map<std::string, Eigen::Isometry3d> poses;
  std::set<std::string> children;
  for (const auto& joint : robot.joints) {
    children.insert(joint.child);
  }
  for (const auto& link : robot.links) {
    if (children.count(link.name) == 0) {
      poses[link.name] = Eigen::Isometry3d::Identity();
    }
  }
  while (poses.size() < robot.links.size()) {
    for (const auto& joint : robot.joints) {
      if (poses.count(joint.parent) == 0 || poses.count(joint.child) != 0) {
        continue;
      }
      const auto it = angles.find(joint.name);
      const double angle = joint.type == JointType::Revolute && it != angles.end() ? it->second : 0.0;
      poses[joint.child] = poses[joint.parent] * joint.parent_T_joint * Eigen::AngleAxisd(angle, joint.axis);
    }
  }
  return poses;
}

Eigen::Vector3d centreOfMass(const RobotDescription& robot, const std::map<std::string, double>& angles) {
  const auto poses = linkPoses(robot, angles);
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (const auto& link : robot.links) {
    weighted += link.mass * (poses.at(link.name) * link.com);
  }
  return weighted / robot.totalMass();
}

template <typename Point, std::size_t N>
double signedArea(const std::array<Point, N>& polygon) {
  double twice_area = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const Point& a = polygon[i];
    const Point& b = polygon[(i + 1) % N];
    twice_area += static_cast<double>(a.x() * b.y() - b.x() * a.y());
  }
  return 0.5 * twice_area;
}

template <typename Point, std::size_t N>
bool inside(const std::array<Point, N>& polygon, const Point& p) {
  bool in = false;
  for (std::size_t i = 0, j = N - 1; i < N; j = i++) {
    const Point& a = polygon[i];
    const Point& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

}  // namespace

TEST_CASE("the NAO has the 24 URDF joints, the URDF link names and two sole frames", "[nao]") {
  for (const Version version : {Version::V5, Version::V6}) {
    const RobotDescription robot = kickdyn::nao::description(version);
    CHECK(robot.revoluteJointNames() == expected_joint_names);
    CHECK(robot.joints.size() == 26);
    REQUIRE(robot.findJoint("LLeg_effector_fixedjoint") != nullptr);
    REQUIRE(robot.findJoint("RLeg_effector_fixedjoint") != nullptr);
    CHECK(robot.findJoint("LLeg_effector_fixedjoint")->type == JointType::Fixed);
    CHECK(robot.findJoint("RLeg_effector_fixedjoint")->type == JointType::Fixed);
    const std::set<std::string> expected_links = {
        "torso",       "Neck",    "Head",        "LShoulder", "LBicep",   "LElbow", "LForeArm",   "l_wrist",
        "RShoulder",   "RBicep",  "RElbow",      "RForeArm",  "r_wrist",  "LPelvis", "LHip",      "LThigh",
        "LTibia",      "LAnklePitch", "l_ankle", "l_sole",    "RPelvis",  "RHip",    "RThigh",    "RTibia",
        "RAnklePitch", "r_ankle", "r_sole"};
    std::set<std::string> links;
    for (const auto& link : robot.links) {
      links.insert(link.name);
    }
    CHECK(links == expected_links);
    CHECK(robot.links.size() == expected_links.size());
    CHECK_NOTHROW(robot.validate());
  }
}

TEST_CASE("NAO total masses equal the sums of the facts' link masses", "[nao]") {
  // Grams from the facts' summary table (V5 column; torso 1049.56 g as in AL-mass4 and URDF5).
  const double central = 1049.56 + 78.42 + 605.33;
  const double arm = 93.04 + 157.77 + 64.83 + 77.61 + 185.33;
  const double leg = 69.81 + 140.53 + 389.68 + 301.42 + 134.16 + 171.84;
  const double v5 = (central + 2.0 * arm + 2.0 * leg) * 1e-3;
  const double v6 = v5 + (659.37 - 605.33) * 1e-3;
  const double m5 = kickdyn::nao::description(Version::V5).totalMass();
  const double m6 = kickdyn::nao::description(Version::V6).totalMass();
  CHECK(m5 == Approx(v5).margin(1e-12));
  CHECK(m6 == Approx(v6).margin(1e-12));
  // The facts' rounded whole-robot figures: 5305 g (V5), 5359 g (V6).
  CHECK(std::abs(m5 - 5.305) < 1e-3);
  CHECK(std::abs(m6 - 5.359) < 1e-3);
  // The public V5 URDF weighs 5.305402 kg with 26 placeholder links of 2 mg (FSR frames, grippers, fingers).
  CHECK(m5 == Approx(5.305402 - 26 * 2e-6).margin(1e-9));
}

TEST_CASE("the V6 differs from the V5 only in the head's mass and COM", "[nao]") {
  const RobotDescription v5 = kickdyn::nao::description(Version::V5);
  const RobotDescription v6 = kickdyn::nao::description(Version::V6);
  REQUIRE(v5.links.size() == v6.links.size());
  for (std::size_t i = 0; i < v5.links.size(); ++i) {
    const LinkDescription& a = v5.links[i];
    const LinkDescription& b = v6.links[i];
    REQUIRE(a.name == b.name);
    CHECK(a.inertia_about_com == b.inertia_about_com);
    if (a.name == "Head") {
      CHECK(a.mass == Approx(0.60533));
      CHECK(b.mass == Approx(0.65937));
      CHECK_THAT(a.com, IsApprox(Eigen::Vector3d(-1.12e-3, 0.0, 52.58e-3), 1e-15));
      CHECK_THAT(b.com, IsApprox(Eigen::Vector3d(1.09e-3, 1.46e-3, 57.19e-3), 1e-15));
    } else {
      CHECK(a.mass == b.mass);
      CHECK(a.com == b.com);
    }
  }
  REQUIRE(v5.joints.size() == v6.joints.size());
  for (std::size_t j = 0; j < v5.joints.size(); ++j) {
    CHECK(v5.joints[j].name == v6.joints[j].name);
    CHECK(v5.joints[j].parent_T_joint.matrix() == v6.joints[j].parent_T_joint.matrix());
    CHECK(v5.joints[j].axis == v6.joints[j].axis);
    CHECK(v5.joints[j].lower == v6.joints[j].lower);
    CHECK(v5.joints[j].upper == v6.joints[j].upper);
  }
}

TEST_CASE("NAO right links and joints mirror the left ones", "[nao]") {
  const RobotDescription robot = kickdyn::nao::description(Version::V5);
  int mirrored_links = 0;
  for (const auto& left : robot.links) {
    if (!isLeft(left.name)) {
      continue;
    }
    const LinkDescription* right = robot.findLink(rightName(left.name));
    REQUIRE(right != nullptr);
    CHECK(right->mass == left.mass);
    CHECK_THAT(right->com, IsApprox(Eigen::Vector3d(left.com.x(), -left.com.y(), left.com.z()), 0.0));
    CHECK_THAT(right->inertia_about_com, IsApprox(mirror * left.inertia_about_com * mirror, 0.0));
    ++mirrored_links;
  }
  CHECK(mirrored_links == 12);

  int mirrored_joints = 0;
  for (const auto& left : robot.joints) {
    if (!isLeft(left.name)) {
      continue;
    }
    INFO(left.name);
    const JointDescription* right = robot.findJoint(rightName(left.name));
    REQUIRE(right != nullptr);
    CHECK(right->type == left.type);
    CHECK(right->parent == (isLeft(left.parent) ? rightName(left.parent) : left.parent));
    CHECK(right->child == rightName(left.child));
    CHECK_THAT(right->parent_T_joint.translation(), IsApprox(mirror * left.parent_T_joint.translation(), 0.0));
    CHECK_THAT(right->parent_T_joint.linear(), IsApprox(Eigen::Matrix3d::Identity(), 0.0));
    CHECK(right->velocity_limit == left.velocity_limit);
    CHECK(right->effort_limit == left.effort_limit);
    ++mirrored_joints;
    if (left.type != JointType::Revolute) {
      continue;
    }
    const bool pitch = left.name.find("Pitch") != std::string::npos;
    const bool hip_yaw_pitch = left.name == "LHipYawPitch";
    if (hip_yaw_pitch) {
      CHECK_THAT(right->axis, IsApprox(Eigen::Vector3d(0.0, 1.0, 1.0) / std::sqrt(2.0), 1e-15));
    } else {
      CHECK(right->axis == left.axis);  // Aldebaran's right axes are +x, +y, +z like the left ones
    }
    if (left.name == "LAnklePitch") {
      // Aldebaran's right ankle-pitch range is its own (URDF5 rad; BH25: −67.97..53.40°).
      CHECK(right->lower == Approx(-67.97 * M_PI / 180.0).margin(1e-4));
      CHECK(right->upper == Approx(53.40 * M_PI / 180.0).margin(1e-4));
    } else if (pitch || hip_yaw_pitch) {
      CHECK(right->lower == left.lower);
      CHECK(right->upper == left.upper);
    } else {
      CHECK(right->lower == -left.upper);
      CHECK(right->upper == -left.lower);
    }
  }
  CHECK(mirrored_joints == 12);
}

TEST_CASE("mirrored NAO configurations give mirrored poses and a COM on the symmetry plane", "[nao]") {
  const RobotDescription robot = kickdyn::nao::description(Version::V5);
  std::map<std::string, double> angles;
  double value = 0.1;
  for (const auto& name : robot.revoluteJointNames()) {
    if (name[0] != 'L') {
      continue;
    }
    value = -1.37 * value + 0.05;  // a spread of angles of both signs, none special
    angles[name] = value;
    const bool same_sign = name.find("Pitch") != std::string::npos;
    angles[rightName(name)] = same_sign ? value : -value;
  }
  angles["HeadPitch"] = 0.3;
  const auto poses = linkPoses(robot, angles);
  for (const auto& link : robot.links) {
    if (!isLeft(link.name)) {
      continue;
    }
    INFO(link.name);
    const Eigen::Isometry3d& left = poses.at(link.name);
    const Eigen::Isometry3d& right = poses.at(rightName(link.name));
    CHECK_THAT(right.translation(), IsApprox(mirror * left.translation(), 1e-15));
    CHECK_THAT(right.linear(), IsApprox(mirror * left.linear() * mirror, 1e-14));
  }
  CHECK(std::abs(centreOfMass(robot, angles).y()) < 1e-14);
}

TEST_CASE("RHipYawPitch mimics LHipYawPitch about axes tilted 45 degrees", "[nao]") {
  const RobotDescription robot = kickdyn::nao::description(Version::V5);
  for (const auto& joint : robot.joints) {
    if (joint.type == JointType::Revolute) {
      CHECK(joint.axis.norm() == Approx(1.0).epsilon(1e-15));
    }
    if (joint.name == "RHipYawPitch") {
      REQUIRE(joint.mimic.has_value());
      CHECK(joint.mimic->joint == "LHipYawPitch");
      CHECK(joint.mimic->multiplier == 1.0);
      CHECK(joint.mimic->offset == 0.0);
    } else {
      CHECK_FALSE(joint.mimic.has_value());
    }
  }
  const Eigen::Vector3d left = robot.findJoint("LHipYawPitch")->axis;
  const Eigen::Vector3d right = robot.findJoint("RHipYawPitch")->axis;
  CHECK(left.x() == 0.0);
  CHECK(std::acos(left.dot(Eigen::Vector3d::UnitY())) == Approx(M_PI / 4.0));
  CHECK(std::acos(right.dot(Eigen::Vector3d::UnitY())) == Approx(M_PI / 4.0));
  CHECK(left.z() < 0.0);
  CHECK(right.z() > 0.0);
}

TEST_CASE("the sole frames hang FootHeight below the ankles and lie 2 HipOffsetY apart", "[nao]") {
  const RobotDescription robot = kickdyn::nao::description(Version::V5);
  for (const char* name : {"LLeg_effector_fixedjoint", "RLeg_effector_fixedjoint"}) {
    const JointDescription* joint = robot.findJoint(name);
    REQUIRE(joint != nullptr);
    CHECK(joint->parent == (name[0] == 'L' ? "l_ankle" : "r_ankle"));
    CHECK(joint->child == (name[0] == 'L' ? "l_sole" : "r_sole"));
    CHECK_THAT(joint->parent_T_joint.matrix(),
               IsApprox(Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.04519)).matrix(), 0.0));
  }
  CHECK(robot.findLink("l_sole")->mass == 0.0);
  CHECK(robot.findLink("r_sole")->mass == 0.0);
  CHECK(kickdyn::nao::dimensions::foot_height == 0.04519);

  const auto poses = linkPoses(robot, {});
  // Zero pose: legs straight, so torso → sole is HipOffset + Thigh + Tibia + FootHeight (AL-links).
  CHECK_THAT(poses.at("l_sole").translation(), IsApprox(Eigen::Vector3d(0.0, 0.05, -0.33309), 1e-15));
  const Eigen::Isometry3d r_sole_T_l_sole = poses.at("r_sole").inverse() * poses.at("l_sole");
  CHECK_THAT(r_sole_T_l_sole.matrix(),
             IsApprox(Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.1, 0.0)).matrix(), 1e-15));
  // Zero pose with the arms forward: the V5's COM lies on the symmetry plane.
  CHECK(std::abs(centreOfMass(robot, {}).y()) < 1e-14);
}

TEST_CASE("COM-centred inertias agree with the manufacturer's about-the-joint values", "[nao]") {
  // AL-mass4 gives inertia about the link origin: I_o = I_com + m (‖c‖² 1 − c cᵀ) (parallel-axis theorem). The
  // margin is the rounding of the facts' COM-centred table (4 significant digits, e.g. torso 0.003084).
  const RobotDescription robot = kickdyn::nao::description(Version::V5);
  auto aboutOrigin = [](const LinkDescription& link) -> Eigen::Matrix3d {
    return link.inertia_about_com +
           link.mass * (link.com.squaredNorm() * Eigen::Matrix3d::Identity() - link.com * link.com.transpose());
  };
  CHECK(aboutOrigin(*robot.findLink("torso"))(0, 0) == Approx(0.0050623).margin(5e-7));  // AL-mass4
  CHECK(aboutOrigin(*robot.findLink("Head"))(0, 0) == Approx(0.0026313).margin(5e-7));   // BH13 (AL values)
}

TEMPLATE_TEST_CASE("NAO sole outlines are counter-clockwise mirror images holding the FSRs", "[nao][feet]", float,
                   double) {
  using Point = Eigen::Matrix<TestType, 2, 1>;
  const auto left = kickdyn::nao::soleOutline<TestType>(Side::Left);
  const auto right = kickdyn::nao::soleOutline<TestType>(Side::Right);
  const TestType tolerance = kickdyn::test::epsilons<TestType>(4);
  // Extent of the left outline (facts: x −50.72..99.42 mm, y −38.77..50.02 mm).
  TestType min_x = left[0].x(), max_x = left[0].x(), min_y = left[0].y(), max_y = left[0].y();
  for (const auto& p : left) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  CHECK(min_x == Approx(-0.05072).margin(tolerance));
  CHECK(max_x == Approx(0.09942).margin(tolerance));
  CHECK(min_y == Approx(-0.03877).margin(tolerance));
  CHECK(max_y == Approx(0.05002).margin(tolerance));
  CHECK(signedArea(left) > 0.0);
  CHECK(signedArea(right) > 0.0);
  CHECK(signedArea(left) == Approx(signedArea(right)).epsilon(1e-6));
  for (std::size_t i = 0; i < left.size(); ++i) {
    const Point& source = left[left.size() - 1 - i];
    CHECK_THAT(right[i], IsApprox(Point(source.x(), -source.y()), TestType(0)));
  }

  using kickdyn::nao::Fsr;
  for (const Fsr fsr : {Fsr::FrontLeft, Fsr::FrontRight, Fsr::RearLeft, Fsr::RearRight}) {
    CHECK(inside(left, kickdyn::nao::fsrPosition<TestType>(Side::Left, fsr)));
    CHECK(inside(right, kickdyn::nao::fsrPosition<TestType>(Side::Right, fsr)));
  }
  // The facts list both feet (BH16–BH25, URDF5), so the right foot is checked against its own table.
  CHECK_THAT(kickdyn::nao::fsrPosition<TestType>(Side::Left, Fsr::FrontLeft),
             IsApprox(Point(TestType(0.07025), TestType(0.0299)), tolerance));
  CHECK_THAT(kickdyn::nao::fsrPosition<TestType>(Side::Left, Fsr::RearRight),
             IsApprox(Point(TestType(-0.02965), TestType(-0.0191)), tolerance));
  CHECK_THAT(kickdyn::nao::fsrPosition<TestType>(Side::Right, Fsr::FrontLeft),
             IsApprox(Point(TestType(0.07025), TestType(0.0231)), tolerance));
  CHECK_THAT(kickdyn::nao::fsrPosition<TestType>(Side::Right, Fsr::FrontRight),
             IsApprox(Point(TestType(0.07025), TestType(-0.0299)), tolerance));
  CHECK_THAT(kickdyn::nao::fsrPosition<TestType>(Side::Right, Fsr::RearLeft),
             IsApprox(Point(TestType(-0.02965), TestType(0.0191)), tolerance));
  CHECK_THAT(kickdyn::nao::fsrPosition<TestType>(Side::Right, Fsr::RearRight),
             IsApprox(Point(TestType(-0.03025), TestType(-0.0299)), tolerance));
}

TEMPLATE_TEST_CASE("NAO IMU positions in the torso frame", "[nao]", float, double) {
  using Vector3 = Eigen::Matrix<TestType, 3, 1>;
  const TestType tolerance = kickdyn::test::epsilons<TestType>(4);
  CHECK_THAT(kickdyn::nao::gyroPosition<TestType>(),
             IsApprox(Vector3(TestType(-0.008), TestType(0.006), TestType(0.029)), tolerance));
  // B-Human places the IMU at (−8, 6.06, 112) mm from the hip midpoint, which is 85 mm below the Torso frame.
  const Vector3 hip_midpoint_to_imu =
      kickdyn::nao::accelerometerPosition<TestType>() +
      Vector3(TestType(0), TestType(0), static_cast<TestType>(kickdyn::nao::dimensions::hip_offset_z));
  CHECK_THAT(hip_midpoint_to_imu, IsApprox(Vector3(TestType(-0.008), TestType(0.00606), TestType(0.112)), tolerance));
}

TEST_CASE("NAO motion cycle and command delay per version", "[nao]") {
  const auto v5 = kickdyn::nao::timing(Version::V5);
  const auto v6 = kickdyn::nao::timing(Version::V6);
  CHECK(v5.motion_cycle == Approx(0.010));
  CHECK(v5.command_delay_cycles == 3);
  CHECK(v5.commandDelay() == Approx(0.030));
  CHECK(v6.motion_cycle == Approx(0.012));
  CHECK(v6.command_delay_cycles == 3);
  CHECK(v6.commandDelay() == Approx(0.036));
}

TEMPLATE_TEST_CASE("the NAO works as a left- and a right-support tree with mirror-image COMs", "[nao][model]", float,
                   double) {
  using Vector3 = Eigen::Matrix<TestType, 3, 1>;
  using VectorX = Eigen::Matrix<TestType, Eigen::Dynamic, 1>;
  const RobotDescription robot = kickdyn::nao::description(Version::V5);
  const kickdyn::Model<TestType> left(robot, "l_sole");
  const kickdyn::Model<TestType> right(robot, "r_sole");
  const kickdyn::Model<TestType> independent(robot, "l_sole", kickdyn::MimicHandling::Independent);
  CHECK(left.numCoordinates() == 23);  // RHipYawPitch follows LHipYawPitch
  CHECK(independent.numCoordinates() == 24);
  CHECK(static_cast<double>(left.totalMass()) == Approx(robot.totalMass()).epsilon(1e-6));
  CHECK(static_cast<double>(right.totalMass()) == Approx(robot.totalMass()).epsilon(1e-6));

  // A configuration and its mirror image (pitch angles kept, roll/yaw angles negated, see nao.hpp).
  std::map<std::string, double> angles;
  std::map<std::string, double> mirrored;
  double value = 0.2;
  for (const auto& name : robot.revoluteJointNames()) {
    if (name[0] != 'L') {
      continue;
    }
    value = -1.11 * value + 0.03;  // angles of both signs up to about 0.7 rad
    const bool pitch = name.find("Pitch") != std::string::npos;
    angles[name] = value;
    angles[rightName(name)] = pitch ? 0.5 * value : -0.5 * value;  // not symmetric itself
    mirrored[rightName(name)] = pitch ? value : -value;
    mirrored[name] = 0.5 * value;
  }
  angles["RHipYawPitch"] = angles["LHipYawPitch"];
  mirrored["LHipYawPitch"] = mirrored["RHipYawPitch"] = angles["LHipYawPitch"];
  angles["HeadPitch"] = mirrored["HeadPitch"] = 0.2;
  angles["HeadYaw"] = 0.1;
  mirrored["HeadYaw"] = -0.1;
  auto coordinates = [](const kickdyn::Model<TestType>& model, const std::map<std::string, double>& values) {
    VectorX q(model.numCoordinates());
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      q(i) = static_cast<TestType>(values.at(model.coordinateName(i)));
    }
    return q;
  };
  kickdyn::Workspace<TestType> left_workspace(left);
  kickdyn::Workspace<TestType> right_workspace(right);
  Vector3 com_left;
  Vector3 com_right;
  REQUIRE(kickdyn::computeCenterOfMass(left, left_workspace, coordinates(left, angles), com_left) ==
          kickdyn::Status::Ok);
  REQUIRE(kickdyn::computeCenterOfMass(right, right_workspace, coordinates(right, mirrored), com_right) ==
          kickdyn::Status::Ok);
  const TestType tolerance = kickdyn::test::epsilons<TestType>(50);
  CHECK_THAT(com_right, IsApprox(Vector3(com_left.x(), -com_left.y(), com_left.z()), tolerance));

  // Against the plain torso-rooted composition of this file.
  const auto poses = linkPoses(robot, angles);
  const Eigen::Vector3d expected = poses.at("l_sole").inverse() * centreOfMass(robot, angles);
  CHECK_THAT(com_left, IsApprox(expected.cast<TestType>().eval(), tolerance));
}
