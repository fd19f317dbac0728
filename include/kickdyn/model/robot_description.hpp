/// @file robot_description.hpp
/// A robot as its builder describes it: named links with mass properties and named joints between them, rooted
/// wherever the source chose (a URDF is usually rooted at the torso). It is configuration data (double, std::string,
/// std::vector); Model<Scalar> is built from it once, rooted at any link (the support foot).
///
/// Conventions (docs/conventions.md): SI units; each link has its own frame; a joint's `parent_T_joint` places the
/// joint frame in the parent link's frame, and the child link's frame equals the joint frame rotated by the joint
/// angle about `axis` (a unit vector in the joint frame), as in URDF. Inertia is about the link's centre of mass,
/// in the link frame's axes (URDF's convention; manufacturer tables about the joint must be converted first).
#pragma once

#include "kickdyn/config.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace kickdyn {

/// A rigid body: mass [kg], centre of mass [m] in its frame, inertia about the COM [kg m²] in its frame's axes.
struct LinkDescription {
  std::string name;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_about_com = Eigen::Matrix3d::Zero();
};

enum class JointType { Revolute, Fixed };

/// `child_angle = multiplier · mimicked_angle + offset` (URDF <mimic>).
struct MimicDescription {
  std::string joint;
  double multiplier = 1.0;
  double offset = 0.0;
};

/// A joint: moves `child` relative to `parent`. Limits in rad, rad/s and N m (informational for the dynamics).
struct JointDescription {
  std::string name;
  JointType type = JointType::Revolute;
  std::string parent;
  std::string child;
  Eigen::Isometry3d parent_T_joint = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity_limit = std::numeric_limits<double>::infinity();
  double effort_limit = std::numeric_limits<double>::infinity();
  std::optional<MimicDescription> mimic;
};

/// True for the rotational inertia of a physical body: its principal moments satisfy the triangle inequality
/// (which implies they are >= 0). Equivalently Σ = tr(I)/2·1 − I is positive semi-definite; that is tested by its
/// principal minors, so no eigen-solver is compiled into every program that includes this header.
inline bool isPhysicalInertia(const Eigen::Matrix3d& inertia_about_com) {
  const Eigen::Matrix3d sigma = 0.5 * inertia_about_com.trace() * Eigen::Matrix3d::Identity() - inertia_about_com;
  const double scale = 1.0 + inertia_about_com.cwiseAbs().maxCoeff();
  const double tol = 1e-12 * scale;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const double minor = sigma(i, i) * sigma(j, j) - sigma(i, j) * sigma(i, j);
    if (sigma(i, i) < -tol || minor < -tol * scale) {
      return false;
    }
  }
  return sigma.determinant() >= -tol * scale * scale;
}

/// A whole robot. validate() checks that it is one tree with consistent, physical data and throws
/// std::invalid_argument naming the first bad link or joint.
struct RobotDescription {
  std::string name;
  std::vector<LinkDescription> links;
  std::vector<JointDescription> joints;

  const LinkDescription* findLink(const std::string& link_name) const noexcept {
    const auto it = std::find_if(links.begin(), links.end(), [&](const auto& l) { return l.name == link_name; });
    return it == links.end() ? nullptr : &*it;
  }

  const JointDescription* findJoint(const std::string& joint_name) const noexcept {
    const auto it = std::find_if(joints.begin(), joints.end(), [&](const auto& j) { return j.name == joint_name; });
    return it == joints.end() ? nullptr : &*it;
  }

  /// Movable (revolute) joints in description order: the coordinate order of everything built from it.
  std::vector<std::string> revoluteJointNames() const {
    std::vector<std::string> names;
    for (const auto& joint : joints) {
      if (joint.type == JointType::Revolute) {
        names.push_back(joint.name);
      }
    }
    return names;
  }

  double totalMass() const noexcept {
    double mass = 0.0;
    for (const auto& link : links) {
      mass += link.mass;
    }
    return mass;
  }

  void validate() const {
    auto fail = [](const std::string& what) { throw std::invalid_argument("kickdyn::RobotDescription: " + what); };
    if (links.empty()) {
      fail("no links");
    }
    for (std::size_t i = 0; i < links.size(); ++i) {
      const auto& link = links[i];
      if (link.name.empty()) {
        fail("link " + std::to_string(i) + " has no name");
      }
      for (std::size_t k = 0; k < i; ++k) {
        if (links[k].name == link.name) {
          fail("link '" + link.name + "' defined twice");
        }
      }
      if (!std::isfinite(link.mass) || link.mass < 0.0) {
        fail("link '" + link.name + "' has mass " + std::to_string(link.mass) + " (must be finite and >= 0)");
      }
      if (!link.com.allFinite() || !link.inertia_about_com.allFinite()) {
        fail("link '" + link.name + "' has a non-finite centre of mass or inertia");
      }
      if ((link.inertia_about_com - link.inertia_about_com.transpose()).cwiseAbs().maxCoeff() >
          1e-12 * (1.0 + link.inertia_about_com.cwiseAbs().maxCoeff())) {
        fail("link '" + link.name + "' has a non-symmetric inertia");
      }
      if (link.mass > 0.0 && !isPhysicalInertia(link.inertia_about_com)) {
        fail("link '" + link.name + "' has an inertia that is not physical (not positive semi-definite or "
             "violating the triangle inequality)");
      }
    }
    std::vector<int> parent_count(links.size(), 0);
    auto linkIndex = [&](const std::string& link_name) {
      for (std::size_t i = 0; i < links.size(); ++i) {
        if (links[i].name == link_name) {
          return static_cast<long>(i);
        }
      }
      return -1L;
    };
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const auto& joint = joints[j];
      const std::string label = "joint '" + joint.name + "'";
      if (joint.name.empty()) {
        fail("joint " + std::to_string(j) + " has no name");
      }
      for (std::size_t k = 0; k < j; ++k) {
        if (joints[k].name == joint.name) {
          fail(label + " defined twice");
        }
      }
      const long parent = linkIndex(joint.parent);
      const long child = linkIndex(joint.child);
      if (parent < 0) {
        fail(label + " names a missing parent link '" + joint.parent + "'");
      }
      if (child < 0) {
        fail(label + " names a missing child link '" + joint.child + "'");
      }
      if (parent == child) {
        fail(label + " connects link '" + joint.parent + "' to itself");
      }
      if (++parent_count[static_cast<std::size_t>(child)] > 1) {
        fail("link '" + joint.child + "' has more than one parent joint");
      }
      if (!joint.parent_T_joint.matrix().allFinite() || !joint.axis.allFinite()) {
        fail(label + " has a non-finite origin or axis");
      }
      const Eigen::Matrix3d rotation = joint.parent_T_joint.linear();
      if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9) {
        fail(label + " has an origin whose rotation is not orthonormal");
      }
      if (joint.type == JointType::Revolute && std::abs(joint.axis.norm() - 1.0) > 1e-9) {
        fail(label + " has an axis that is not unit length (normalise on import)");
      }
      if (joint.lower > joint.upper) {
        fail(label + " has lower limit > upper limit");
      }
      if (joint.mimic) {
        const JointDescription* mimicked = findJoint(joint.mimic->joint);
        if (mimicked == nullptr || mimicked->type != JointType::Revolute || joint.type != JointType::Revolute) {
          fail(label + " mimics '" + joint.mimic->joint + "', which is not a revolute joint of this robot");
        }
        if (mimicked->mimic) {
          fail(label + " mimics '" + joint.mimic->joint + "', which itself mimics another joint");
        }
        if (!std::isfinite(joint.mimic->multiplier) || !std::isfinite(joint.mimic->offset)) {
          fail(label + " has a non-finite mimic multiplier or offset");
        }
      }
    }
    const auto roots = std::count(parent_count.begin(), parent_count.end(), 0);
    if (roots != 1) {
      fail("the links form " + std::to_string(roots) + " trees, not one (every link but the root needs a joint)");
    }
    // One root and one parent for every other link: a cycle would leave the root unreachable from some link.
    for (std::size_t i = 0; i < links.size(); ++i) {
      std::string current = links[i].name;
      for (std::size_t steps = 0;; ++steps) {
        if (steps > links.size()) {
          fail("the joints form a cycle through link '" + links[i].name + "'");
        }
        const auto it = std::find_if(joints.begin(), joints.end(), [&](const auto& jd) { return jd.child == current; });
        if (it == joints.end()) {
          break;
        }
        current = it->parent;
      }
    }
  }
};

}  // namespace kickdyn
