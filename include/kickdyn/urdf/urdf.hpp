/// @file urdf.hpp
/// Optional component kickdyn::urdf: a URDF file or string as a validated RobotDescription (needs urdfdom).
///
/// Accepted: revolute, continuous (a revolute joint with infinite limits) and fixed joints; `<inertial>` (mass,
/// COM = inertial origin, inertia about the COM in the inertial frame, rotated into the link frame: I = R I' Rᵀ);
/// `<mimic>` (multiplier 1 and offset 0 when omitted). Links without `<inertial>` are massless. Axes are
/// normalised. Visuals, collisions, meshes, materials, transmissions and plugins are ignored. The URDF's own tree
/// and root are kept (re-rooting is the Model builder's job); links and joints keep their document order, so the
/// movable joints' order in the file is the coordinate order.
/// Refused with std::invalid_argument naming the problem: an unreadable file, malformed XML, a joint naming a
/// missing link, prismatic/floating/planar (or unknown) joints, an `<inertial>` with mass <= 0, an inertia that is
/// not positive definite, non-finite numbers (nan, inf, overflow), and whatever urdfdom or
/// RobotDescription::validate() refuse (their message is passed on).
/// Units are URDF's: SI, radians. Not thread-safe with other urdfdom users: urdfdom's log output is captured while
/// parsing (so that its reasons appear in the exception instead of on stderr).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/model/robot_description.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace kickdyn::urdf {

namespace detail {

inline const std::string error_prefix = "kickdyn::urdf: ";

[[noreturn]] inline void fail(const std::string& what) { throw std::invalid_argument(error_prefix + what); }

inline std::string quoted(const char* text) { return "'" + std::string(text == nullptr ? "" : text) + "'"; }

/// Collects urdfdom's console_bridge messages for the lifetime of the object instead of printing them.
class LogCapture : public console_bridge::OutputHandler {
 public:
  LogCapture() { console_bridge::useOutputHandler(this); }
  ~LogCapture() override { console_bridge::restorePreviousOutputHandler(); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      messages_ += (messages_.empty() ? "" : "; ") + text;
    }
  }
  const std::string& messages() const noexcept { return messages_; }

 private:
  std::string messages_;
};

/// "link 'foot'" or "joint 'knee'" for the element or its nearest <link>/<joint> ancestor.
inline std::string owner(const TiXmlElement* element) {
  for (const TiXmlNode* node = element; node != nullptr; node = node->Parent()) {
    const TiXmlElement* e = node->ToElement();
    if (e != nullptr && (e->ValueStr() == "link" || e->ValueStr() == "joint")) {
      return e->ValueStr() + " " + quoted(e->Attribute("name"));
    }
  }
  return "robot";
}

/// urdfdom reads numbers with an istream, which refuses "nan" and "inf" with a generic message; strtod accepts
/// them (and turns overflow into inf), so every numeric attribute is checked here first for a precise message.
inline void checkFinite(const TiXmlElement* element) {
  static const std::set<std::string> numeric = {"xyz",     "rpy",      "value",      "ixx",    "ixy",   "ixz",
                                                "iyy",     "iyz",      "izz",        "lower",  "upper", "effort",
                                                "velocity", "multiplier", "offset", "damping", "friction"};
  for (const TiXmlAttribute* a = element->FirstAttribute(); a != nullptr; a = a->Next()) {
    if (numeric.count(a->Name()) == 0) {
      continue;
    }
    std::istringstream tokens(a->ValueStr());
    std::string token;
    while (tokens >> token) {
      char* end = nullptr;
      const double value = std::strtod(token.c_str(), &end);
      if (end != token.c_str() && *end == '\0' && !std::isfinite(value)) {
        fail(owner(element) + ": <" + element->ValueStr() + " " + a->Name() + "=\"" + a->ValueStr() +
             "\"> holds a non-finite number");
      }
    }
  }
  for (const TiXmlElement* child = element->FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement()) {
    checkFinite(child);
  }
}

/// Link and joint names in document order, after checking what urdfdom would report vaguely or not at all.
struct DocumentOrder {
  std::vector<std::string> links;
  std::vector<std::string> joints;
};

inline std::string linkOf(const TiXmlElement* joint, const char* role) {
  const TiXmlElement* element = joint->FirstChildElement(role);
  const char* name = element == nullptr ? nullptr : element->Attribute("link");
  if (name == nullptr) {
    fail("joint " + quoted(joint->Attribute("name")) + " has no <" + role + " link=\"...\">");
  }
  return name;
}

inline DocumentOrder checkStructure(TiXmlElement* robot) {
  DocumentOrder order;
  std::set<std::string> links;
  for (TiXmlElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (name == nullptr || *name == '\0') {
      fail("a <link> has no name");
    }
    if (!links.insert(name).second) {
      fail("link " + quoted(name) + " is defined twice");
    }
    order.links.emplace_back(name);
    // Geometry is irrelevant to the dynamics and must not make parsing fail (unreadable meshes, odd materials).
    for (const char* ignored : {"visual", "collision"}) {
      while (TiXmlElement* child = link->FirstChildElement(ignored)) {
        link->RemoveChild(child);
      }
    }
  }
  if (order.links.empty()) {
    fail("the robot has no <link>");
  }
  std::set<std::string> joints;
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    if (name == nullptr || *name == '\0') {
      fail("a <joint> has no name");
    }
    if (!joints.insert(name).second) {
      fail("joint " + quoted(name) + " is defined twice");
    }
    const std::string type = joint->Attribute("type") == nullptr ? "" : joint->Attribute("type");
    if (type == "prismatic" || type == "floating" || type == "planar") {
      fail("joint " + quoted(name) + " has type '" + type +
           "', which kickdyn does not support (only revolute, continuous and fixed)");
    }
    if (type != "revolute" && type != "continuous" && type != "fixed") {
      fail("joint " + quoted(name) + " has unknown type '" + type + "' (expected revolute, continuous or fixed)");
    }
    for (const char* role : {"parent", "child"}) {
      const std::string link = linkOf(joint, role);
      if (links.count(link) == 0) {
        fail("joint " + quoted(name) + " names " + role + " link '" + link + "', which is not defined");
      }
    }
    order.joints.emplace_back(name);
  }
  return order;
}

inline Eigen::Isometry3d toIsometry(const ::urdf::Pose& pose) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).toRotationMatrix();
  transform.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return transform;
}

inline LinkDescription toLink(const ::urdf::Link& link) {
  LinkDescription description;
  description.name = link.name;
  if (!link.inertial) {
    return description;  // massless, as URDF means it (not a default 1 kg)
  }
  const ::urdf::Inertial& inertial = *link.inertial;
  const std::string label = "link '" + link.name + "'";
  if (!(inertial.mass > 0.0)) {
    std::ostringstream mass;
    mass << inertial.mass;
    fail(label + " has an <inertial> with mass " + mass.str() +
         " kg (must be positive; leave out <inertial> for a massless link)");
  }
  Eigen::Matrix3d inertia;
  inertia << inertial.ixx, inertial.ixy, inertial.ixz,  //
      inertial.ixy, inertial.iyy, inertial.iyz,         //
      inertial.ixz, inertial.iyz, inertial.izz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia, Eigen::EigenvaluesOnly);
  if (!(eigen.eigenvalues().minCoeff() > 0.0)) {
    std::ostringstream moments;
    moments << eigen.eigenvalues().transpose();
    fail(label + " has an inertia that is not positive definite (principal moments " + moments.str() + " kg m^2)");
  }
  const Eigen::Isometry3d link_T_inertial = toIsometry(inertial.origin);
  description.mass = inertial.mass;
  description.com = link_T_inertial.translation();
  // URDF gives the inertia in the inertial frame's axes; the description wants the link frame's.
  description.inertia_about_com = link_T_inertial.linear() * inertia * link_T_inertial.linear().transpose();
  return description;
}

inline JointDescription toJoint(const ::urdf::Joint& joint) {
  JointDescription description;
  description.name = joint.name;
  description.parent = joint.parent_link_name;
  description.child = joint.child_link_name;
  description.parent_T_joint = toIsometry(joint.parent_to_joint_origin_transform);
  if (joint.type == ::urdf::Joint::FIXED) {
    description.type = JointType::Fixed;
    return description;
  }
  description.type = JointType::Revolute;
  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!(axis.norm() > 1e-12)) {
    fail("joint '" + joint.name + "' has an axis of zero length");
  }
  description.axis = axis.normalized();
  if (joint.limits) {
    if (joint.type == ::urdf::Joint::REVOLUTE) {
      description.lower = joint.limits->lower;
      description.upper = joint.limits->upper;
    }
    description.velocity_limit = joint.limits->velocity;
    description.effort_limit = joint.limits->effort;
  }
  if (joint.mimic) {
    description.mimic = MimicDescription{joint.mimic->joint_name, joint.mimic->multiplier, joint.mimic->offset};
  }
  return description;
}

}  // namespace detail

/// Parses URDF text. Throws std::invalid_argument (see the file comment) and returns a validated description.
inline RobotDescription parseString(const std::string& xml) {
  using detail::fail;
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error()) {
    const std::string where = document.ErrorRow() > 0 ? " at line " + std::to_string(document.ErrorRow()) +
                                                            ", column " + std::to_string(document.ErrorCol())
                                                      : "";
    fail("malformed XML" + where + ": " + document.ErrorDesc());
  }
  TiXmlElement* robot = document.RootElement();
  if (robot == nullptr || robot->ValueStr() != "robot") {
    fail("the document's root element is " +
         (robot == nullptr ? std::string("missing") : "<" + robot->ValueStr() + ">") + ", not <robot>");
  }
  const detail::DocumentOrder order = detail::checkStructure(robot);
  for (const char* tag : {"link", "joint"}) {
    for (const TiXmlElement* e = robot->FirstChildElement(tag); e != nullptr; e = e->NextSiblingElement(tag)) {
      detail::checkFinite(e);
    }
  }

  std::string stripped;
  stripped << document;
  ::urdf::ModelInterfaceSharedPtr model;
  std::string urdfdom_messages;
  {
    detail::LogCapture capture;
    try {
      model = ::urdf::parseURDF(stripped);
    } catch (const std::exception& error) {
      fail(std::string("urdfdom refused the model: ") + error.what());
    }
    urdfdom_messages = capture.messages();
  }
  if (!model) {
    fail("urdfdom refused the model: " +
         (urdfdom_messages.empty() ? std::string("no reason given") : urdfdom_messages));
  }

  RobotDescription description;
  description.name = model->getName();
  for (const auto& name : order.links) {
    description.links.push_back(detail::toLink(*model->getLink(name)));
  }
  for (const auto& name : order.joints) {
    description.joints.push_back(detail::toJoint(*model->getJoint(name)));
  }
  description.validate();
  return description;
}

/// Reads and parses a URDF file; errors name the file.
inline RobotDescription parseFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    detail::fail("cannot read file '" + path + "' (" +
                 (std::filesystem::exists(path, error) ? "not a regular file" : "no such file") + ")");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) {
    text << in.rdbuf();
  }
  if (!in || in.bad()) {
    detail::fail("cannot read file '" + path + "'");
  }
  try {
    return parseString(text.str());
  } catch (const std::invalid_argument& parse_error) {
    std::string reason = parse_error.what();
    if (reason.rfind(detail::error_prefix, 0) == 0) {
      reason.erase(0, detail::error_prefix.size());
    }
    throw std::invalid_argument(detail::error_prefix + "file '" + path + "': " + reason);
  }
}

}  // namespace kickdyn::urdf
