/// @file urdf_writer.hpp
/// Writes a RobotDescription as URDF text (17 significant digits), for round-trip tests of the URDF importer.
///
/// Massless links get no <inertial>; a revolute joint with both limits infinite becomes "continuous"; infinite
/// velocity/effort limits of a continuous joint are left out (no <limit>). Inertia is written in the link frame
/// (inertial rpy 0), origins as xyz + rpy with URDF's R = Rz(yaw) Ry(pitch) Rx(roll).
#pragma once

#include "kickdyn/model/robot_description.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace kickdyn::test {

inline Eigen::Vector3d urdfRpy(const Eigen::Matrix3d& r) {
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), std::atan2(-r(2, 0), std::hypot(r(2, 1), r(2, 2))),
                         std::atan2(r(1, 0), r(0, 0)));
}

inline std::string toUrdf(const RobotDescription& robot) {
  std::ostringstream out;
  out << std::setprecision(17);
  auto triple = [&out](const Eigen::Vector3d& v) { out << v.x() << ' ' << v.y() << ' ' << v.z(); };
  out << "<?xml version=\"1.0\"?>\n<robot name=\"" << robot.name << "\">\n";
  for (const auto& link : robot.links) {
    out << "  <link name=\"" << link.name << "\">\n";
    if (link.mass > 0.0) {
      const Eigen::Matrix3d& i = link.inertia_about_com;
      out << "    <inertial>\n      <origin xyz=\"";
      triple(link.com);
      out << "\" rpy=\"0 0 0\"/>\n      <mass value=\"" << link.mass << "\"/>\n"
          << "      <inertia ixx=\"" << i(0, 0) << "\" ixy=\"" << i(0, 1) << "\" ixz=\"" << i(0, 2) << "\" iyy=\""
          << i(1, 1) << "\" iyz=\"" << i(1, 2) << "\" izz=\"" << i(2, 2) << "\"/>\n    </inertial>\n";
    }
    out << "  </link>\n";
  }
  for (const auto& joint : robot.joints) {
    const bool continuous =
        joint.type == JointType::Revolute && std::isinf(joint.lower) && std::isinf(joint.upper);
    const char* type = joint.type == JointType::Fixed ? "fixed" : continuous ? "continuous" : "revolute";
    out << "  <joint name=\"" << joint.name << "\" type=\"" << type << "\">\n"
        << "    <parent link=\"" << joint.parent << "\"/>\n    <child link=\"" << joint.child << "\"/>\n"
        << "    <origin xyz=\"";
    triple(joint.parent_T_joint.translation());
    out << "\" rpy=\"";
    triple(urdfRpy(joint.parent_T_joint.linear()));
    out << "\"/>\n";
    if (joint.type == JointType::Revolute) {
      out << "    <axis xyz=\"";
      triple(joint.axis);
      out << "\"/>\n";
      if (!continuous || std::isfinite(joint.velocity_limit) || std::isfinite(joint.effort_limit)) {
        out << "    <limit";
        if (!continuous) {
          out << " lower=\"" << joint.lower << "\" upper=\"" << joint.upper << "\"";
        }
        out << " effort=\"" << joint.effort_limit << "\" velocity=\"" << joint.velocity_limit << "\"/>\n";
      }
    }
    if (joint.mimic) {
      out << "    <mimic joint=\"" << joint.mimic->joint << "\" multiplier=\"" << joint.mimic->multiplier
          << "\" offset=\"" << joint.mimic->offset << "\"/>\n";
    }
    out << "  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace kickdyn::test
