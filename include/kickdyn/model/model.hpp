/// @file model.hpp
/// The immutable kinematic tree of a robot, rooted at any of its links (the support foot's sole), built once from a
/// RobotDescription.
///
/// Bodies: body 0 is the root (the root link plus every link welded to it by fixed joints); every other body is moved
/// by exactly one revolute joint relative to its parent, and bodies are in topological order (parent < child).
/// Fixed joints are merged: their child links become part of the parent's body.
///
/// Frames: each body has an internal frame whose z axis is its joint axis, so that
/// `parent_T_body(θ) = parent_T_joint · Rz(θ)` with a constant `parent_T_joint`. The root body's frame is the root
/// link's frame (for a sole: the sole frame, the world frame of the dynamics). Link frames are reached through
/// `body_T_link` (see LinkFrame). SI units throughout.
///
/// Re-rooting (kickdyn ZMP-derivative note, Sect. 7): a joint on the path from the new root to the description's
/// root is traversed upwards; its axis is negated and its origin transform inverted, so that every joint angle keeps
/// the meaning and sign it has in the description: the description's child link is always rotated by +θ about the
/// axis relative to the description's parent link.
///
/// Coordinates: q holds one angle per independent revolute joint, in description order. A joint with a mimic tag is
/// either its own coordinate (MimicHandling::Independent) or follows θ = k·q_mimicked + c (MimicHandling::Coupled);
/// derivatives are then reported per coordinate (chain rule: column of q_mimicked += k · column of the mimic joint).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/model/dynamics_frame.hpp"
#include "kickdyn/model/robot_description.hpp"
#include "kickdyn/spatial/inertia.hpp"
#include "kickdyn/spatial/transform.hpp"

#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace kickdyn {

/// How a joint with a mimic tag enters the coordinates.
enum class MimicHandling {
  Coupled,      ///< θ_mimic = k·q_mimicked + c; no coordinate of its own (the NAO's single HipYawPitch motor)
  Independent,  ///< every revolute joint is its own coordinate
};

/// Where a link's frame sits: on body `body`, at the constant `body_X_link`.
template <typename Scalar>
struct LinkFrame {
  std::string name;
  Eigen::Index body = 0;
  PluckerTransform<Scalar> body_X_link;
};

/// The constant rotation parent_R_joint of a joint, classified once at model build so that the body-frame wrench pass
/// can move vectors through it with compile-time index patterns (no signs, no indexed loads) where it can.
enum class JointFrameKind : unsigned char {
  Identity,           ///< parent_R_joint = 1
  CyclicX,            ///< columns (e_y, e_z, e_x): the joint axis is the parent's x
  CyclicY,            ///< columns (e_z, e_x, e_y): the joint axis is the parent's y
  SignedPermutation,  ///< any other signed permutation (permutation, permutation_sign)
  General,            ///< a general rotation
};

/// A body moved by one revolute joint. Mass properties in the body frame (whose z axis is the joint axis).
template <typename Scalar>
struct JointBody {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  std::string joint_name;
  Eigen::Index parent = 0;                     ///< index of the parent body (< this body's index)
  Matrix3 parent_R_joint = Matrix3::Identity();  ///< joint frame (z = axis) in the parent body's frame
  Vector3 parent_p_joint = Vector3::Zero();    ///< joint origin in the parent body's frame [m]
  bool at_parent_origin = true;                ///< parent_p_joint is exactly zero: the passes skip its lever arm
  /// When parent_R_joint is a signed permutation (an axis-aligned joint), its column k is
  /// permutation_sign[k]·e_{permutation[k]}, so that the forward pass can skip a 3×3 product.
  bool is_signed_permutation = false;
  int permutation[3] = {0, 1, 2};
  Scalar permutation_sign[3] = {Scalar(1), Scalar(1), Scalar(1)};
  JointFrameKind frame_kind = JointFrameKind::General;  ///< the class of parent_R_joint (consistent with the above)
  Eigen::Index coordinate = 0;                 ///< index into q of the coordinate driving this joint
  Scalar multiplier = Scalar(1);               ///< θ = multiplier·q[coordinate] + offset
  Scalar offset = Scalar(0);                   ///< [rad]
  Scalar mass = Scalar(0);                     ///< [kg], links welded to this body included
  Vector3 com = Vector3::Zero();               ///< centre of mass in the body frame [m]
  Matrix3 inertia_about_com = Matrix3::Zero();  ///< about the COM, body-frame axes [kg m²]
};

template <typename Scalar>
class Model {
 public:
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// Builds the tree of `description` rooted at `root_link`. Throws std::invalid_argument if the description is
  /// invalid (RobotDescription::validate) or the root link does not exist.
  Model(const RobotDescription& description, const std::string& root_link,
        MimicHandling mimic_handling = MimicHandling::Coupled);

  const std::string& robotName() const noexcept { return robot_name_; }
  const std::string& rootLink() const noexcept { return root_link_; }
  MimicHandling mimicHandling() const noexcept { return mimic_handling_; }

  /// Number of bodies including the root: numJoints() + 1.
  Eigen::Index numBodies() const noexcept { return static_cast<Eigen::Index>(bodies_.size()) + 1; }
  /// Number of revolute joints (one per non-root body).
  Eigen::Index numJoints() const noexcept { return static_cast<Eigen::Index>(bodies_.size()); }
  /// Number of coordinates n = size of q, q̇, q̈ and the column count of every derivative matrix.
  Eigen::Index numCoordinates() const noexcept { return static_cast<Eigen::Index>(coordinate_names_.size()); }

  /// Body i ≥ 1 (the joint moving it); body 0 is the root and has no joint.
  const JointBody<Scalar>& body(Eigen::Index i) const noexcept {
    KICKDYN_ASSERT(i >= 1 && i < numBodies());
    return bodies_[static_cast<std::size_t>(i - 1)];
  }

  /// The dynamics frame of body i ≥ 1 (model/dynamics_frame.hpp), used by the wrench-derivative pass.
  const DynamicsFrame<Scalar>& dynamicsFrame(Eigen::Index i) const noexcept {
    KICKDYN_ASSERT(i >= 1 && i < numBodies());
    return dynamics_frames_[static_cast<std::size_t>(i - 1)];
  }

  /// Inertia of the root body (the root link and everything welded to it) in the root frame, about its origin.
  const SpatialInertia<Scalar>& rootInertia() const noexcept { return root_inertia_; }
  /// Mass of the whole robot [kg].
  Scalar totalMass() const noexcept { return total_mass_; }

  /// Name of coordinate i: the revolute joint whose angle it is.
  const std::string& coordinateName(Eigen::Index i) const noexcept {
    return coordinate_names_[static_cast<std::size_t>(i)];
  }
  const std::vector<std::string>& coordinateNames() const noexcept { return coordinate_names_; }
  /// Index in q of the joint called `joint_name`; none for unknown, fixed or (when coupled) mimic joints.
  std::optional<Eigen::Index> coordinateIndex(const std::string& joint_name) const noexcept {
    for (std::size_t i = 0; i < coordinate_names_.size(); ++i) {
      if (coordinate_names_[i] == joint_name) {
        return static_cast<Eigen::Index>(i);
      }
    }
    return std::nullopt;
  }
  /// Index of the body moved by revolute joint `joint_name`; none if there is no such joint.
  std::optional<Eigen::Index> bodyOfJoint(const std::string& joint_name) const noexcept {
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      if (bodies_[i].joint_name == joint_name) {
        return static_cast<Eigen::Index>(i) + 1;
      }
    }
    return std::nullopt;
  }

  const std::vector<LinkFrame<Scalar>>& links() const noexcept { return links_; }
  /// Index into links() of the link called `link_name`; none if absent.
  std::optional<Eigen::Index> linkIndex(const std::string& link_name) const noexcept {
    for (std::size_t i = 0; i < links_.size(); ++i) {
      if (links_[i].name == link_name) {
        return static_cast<Eigen::Index>(i);
      }
    }
    return std::nullopt;
  }
  /// Throwing variant for configuration code.
  Eigen::Index requireLink(const std::string& link_name) const {
    const auto index = linkIndex(link_name);
    if (!index) {
      throw std::invalid_argument("kickdyn::Model: no link '" + link_name + "' in robot '" + robot_name_ + "'");
    }
    return *index;
  }

 private:
  std::string robot_name_;
  std::string root_link_;
  MimicHandling mimic_handling_;
  std::vector<JointBody<Scalar>> bodies_;
  std::vector<DynamicsFrame<Scalar>> dynamics_frames_;
  std::vector<LinkFrame<Scalar>> links_;
  std::vector<std::string> coordinate_names_;
  SpatialInertia<Scalar> root_inertia_;
  Scalar total_mass_ = Scalar(0);
};

namespace detail {

/// A rotation taking e_z to the unit vector `axis`; an exact signed permutation for the coordinate axes ±e_k.
inline Eigen::Matrix3d rotationFromZTo(const Eigen::Vector3d& axis) {
  for (int k = 0; k < 3; ++k) {
    for (double sign : {1.0, -1.0}) {
      if ((axis - sign * Eigen::Vector3d::Unit(k)).cwiseAbs().maxCoeff() < 1e-12) {
        // Columns (x, y, z) with z = sign·e_k and x × y = z: a cyclic or sign-flipped choice of the other two axes.
        Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
        const int first = sign > 0 ? (k + 1) % 3 : (k + 2) % 3;
        const int second = sign > 0 ? (k + 2) % 3 : (k + 1) % 3;
        c(first, 0) = 1.0;
        c(second, 1) = 1.0;
        c(k, 2) = sign;
        return c;
      }
    }
  }
  // Any other axis: the branch-free orthonormal basis (b1, b2, axis) of Duff et al. 2017, Listing 3; exact to
  // rounding for every unit axis (no division by a vanishing 1 + a_z).
  const double sign = std::copysign(1.0, axis.z());
  const double a = -1.0 / (sign + axis.z());
  const double b = axis.x() * axis.y() * a;
  Eigen::Matrix3d c;
  c.col(0) << 1.0 + sign * axis.x() * axis.x() * a, sign * b, -sign * axis.x();
  c.col(1) << b, sign + axis.y() * axis.y() * a, -axis.y();
  c.col(2) = axis;
  return c;
}

/// If `r` is a signed permutation (one ±1 per column, zeros elsewhere, to 1e-14), column k of r is
/// sign[k]·e_{index[k]}; returns false otherwise.
inline bool signedPermutation(const Eigen::Matrix3d& r, int index[3], double sign[3]) {
  for (int k = 0; k < 3; ++k) {
    int found = -1;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(std::abs(r(i, k)) - 1.0) < 1e-14) {
        found = i;
      } else if (std::abs(r(i, k)) > 1e-14) {
        return false;
      }
    }
    if (found < 0) {
      return false;
    }
    index[k] = found;
    sign[k] = r(found, k) > 0 ? 1.0 : -1.0;
  }
  return true;
}

}  // namespace detail

template <typename Scalar>
Model<Scalar>::Model(const RobotDescription& description, const std::string& root_link, MimicHandling mimic_handling)
    : robot_name_(description.name), root_link_(root_link), mimic_handling_(mimic_handling) {
  description.validate();
  const std::size_t link_count = description.links.size();
  std::size_t root = link_count;
  for (std::size_t i = 0; i < link_count; ++i) {
    if (description.links[i].name == root_link) {
      root = i;
    }
  }
  if (root == link_count) {
    throw std::invalid_argument("kickdyn::Model: root link '" + root_link + "' is not a link of robot '" +
                                description.name + "'");
  }
  auto linkIndexOf = [&](const std::string& name) {
    std::size_t i = 0;
    while (description.links[i].name != name) {
      ++i;
    }
    return i;
  };

  // Coordinates: revolute joints in description order, mimic joints excluded when coupled.
  std::vector<std::string> revolute = description.revoluteJointNames();
  for (const auto& name : revolute) {
    const JointDescription* joint = description.findJoint(name);
    if (mimic_handling == MimicHandling::Independent || !joint->mimic) {
      coordinate_names_.push_back(name);
    }
  }
  auto coordinateOf = [&](const std::string& name) {
    std::size_t i = 0;
    while (coordinate_names_[i] != name) {
      ++i;
    }
    return static_cast<Eigen::Index>(i);
  };

  // Walk the undirected tree from the new root, depth first, children in description order.
  struct Pending {
    std::size_t link;
  };
  std::vector<Eigen::Index> body_of_link(link_count, -1);
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> body_T_link(link_count,
                                                                                        Eigen::Isometry3d::Identity());
  std::vector<bool> joint_used(description.joints.size(), false);
  struct BodyDouble {
    JointBody<double> body;
    SpatialInertia<double> inertia;  // in the body frame, about its origin
  };
  std::vector<BodyDouble> built;
  SpatialInertia<double> root_inertia;
  body_of_link[root] = 0;
  std::vector<Pending> stack{{root}};
  while (!stack.empty()) {
    const std::size_t a = stack.back().link;
    stack.pop_back();
    const std::string& a_name = description.links[a].name;
    // Collect the joints of link a not yet traversed; push in reverse so the first is visited first.
    std::vector<std::size_t> next;
    for (std::size_t j = 0; j < description.joints.size(); ++j) {
      const auto& joint = description.joints[j];
      if (joint_used[j] || (joint.parent != a_name && joint.child != a_name)) {
        continue;
      }
      joint_used[j] = true;
      const bool upwards = joint.child == a_name;  // traversed against the description's direction
      const std::size_t b = linkIndexOf(upwards ? joint.parent : joint.child);
      const Eigen::Isometry3d& x_o = joint.parent_T_joint;
      if (joint.type == JointType::Fixed) {
        body_of_link[b] = body_of_link[a];
        body_T_link[b] = body_T_link[a] * (upwards ? x_o.inverse() : x_o);
      } else {
        const Eigen::Vector3d axis = (upwards ? -1.0 : 1.0) * joint.axis.normalized();
        const Eigen::Matrix3d c = detail::rotationFromZTo(axis);
        const Eigen::Isometry3d parent_T_joint = body_T_link[a] * (upwards ? Eigen::Isometry3d::Identity() : x_o);
        BodyDouble entry;
        entry.body.joint_name = joint.name;
        entry.body.parent = body_of_link[a];
        entry.body.parent_R_joint = parent_T_joint.linear() * c;
        entry.body.parent_p_joint = parent_T_joint.translation();
        if (joint.mimic && mimic_handling == MimicHandling::Coupled) {
          entry.body.coordinate = coordinateOf(joint.mimic->joint);
          entry.body.multiplier = joint.mimic->multiplier;
          entry.body.offset = joint.mimic->offset;
        } else {
          entry.body.coordinate = coordinateOf(joint.name);
        }
        built.push_back(entry);
        body_of_link[b] = static_cast<Eigen::Index>(built.size());
        Eigen::Isometry3d joint_T_link = Eigen::Isometry3d::Identity();
        joint_T_link.linear() = c.transpose();
        body_T_link[b] = upwards ? joint_T_link * x_o.inverse() : joint_T_link;
      }
      next.push_back(b);
    }
    for (auto it = next.rbegin(); it != next.rend(); ++it) {
      stack.push_back({*it});
    }
  }

  // Mass properties: every link adds its inertia, moved into its body's frame.
  for (std::size_t i = 0; i < link_count; ++i) {
    const auto& link = description.links[i];
    const SpatialInertia<double> in_link =
        SpatialInertia<double>::fromCom(link.mass, link.com, link.inertia_about_com);
    const SpatialInertia<double> in_body = PluckerTransform<double>::fromIsometry(body_T_link[i]).applyToInertia(in_link);
    const Eigen::Index body = body_of_link[i];
    if (body == 0) {
      root_inertia += in_body;
    } else {
      built[static_cast<std::size_t>(body - 1)].inertia += in_body;
    }
  }

  root_inertia_ = root_inertia.cast<Scalar>();
  double total_mass = root_inertia.mass;
  std::vector<JointBody<double>> exact_bodies;
  for (const auto& entry : built) {
    JointBody<Scalar> body;
    JointBody<double> exact;
    body.joint_name = entry.body.joint_name;
    body.parent = entry.body.parent;
    int index[3];
    double sign[3];
    Eigen::Matrix3d parent_R_joint = entry.body.parent_R_joint;
    if (detail::signedPermutation(parent_R_joint, index, sign)) {
      // Snap the rounding noise (< 1e-14) so that the matrix and its permutation form agree exactly.
      parent_R_joint.setZero();
      body.is_signed_permutation = true;
      for (int k = 0; k < 3; ++k) {
        parent_R_joint(index[k], k) = sign[k];
        body.permutation[k] = index[k];
        body.permutation_sign[k] = static_cast<Scalar>(sign[k]);
      }
      const bool unsigned_permutation = sign[0] > 0 && sign[1] > 0 && sign[2] > 0;
      body.frame_kind = JointFrameKind::SignedPermutation;
      if (unsigned_permutation && index[0] == 0 && index[1] == 1 && index[2] == 2) {
        body.frame_kind = JointFrameKind::Identity;
      } else if (unsigned_permutation && index[0] == 1 && index[1] == 2 && index[2] == 0) {
        body.frame_kind = JointFrameKind::CyclicX;
      } else if (unsigned_permutation && index[0] == 2 && index[1] == 0 && index[2] == 1) {
        body.frame_kind = JointFrameKind::CyclicY;
      }
    }
    body.parent_R_joint = parent_R_joint.template cast<Scalar>();
    body.parent_p_joint = entry.body.parent_p_joint.template cast<Scalar>();
    body.at_parent_origin = entry.body.parent_p_joint.isZero(0.0);
    body.coordinate = entry.body.coordinate;
    body.multiplier = static_cast<Scalar>(entry.body.multiplier);
    body.offset = static_cast<Scalar>(entry.body.offset);
    body.mass = static_cast<Scalar>(entry.inertia.mass);
    body.com = entry.inertia.com().template cast<Scalar>();
    body.inertia_about_com = entry.inertia.inertiaAboutCom().template cast<Scalar>();
    bodies_.push_back(body);
    exact.parent = entry.body.parent;
    exact.parent_R_joint = parent_R_joint;
    exact.parent_p_joint = entry.body.parent_p_joint;
    exact.at_parent_origin = body.at_parent_origin;
    exact.coordinate = body.coordinate;
    exact.multiplier = entry.body.multiplier;
    exact.offset = entry.body.offset;
    exact.mass = entry.inertia.mass;
    exact.com = entry.inertia.com();
    exact.inertia_about_com = entry.inertia.inertiaAboutCom();
    exact_bodies.push_back(exact);
    total_mass += entry.inertia.mass;
  }
  total_mass_ = static_cast<Scalar>(total_mass);
  for (const DynamicsFrame<double>& frame : detail::buildDynamicsFrames(exact_bodies)) {
    dynamics_frames_.push_back(frame.template cast<Scalar>());
  }
  for (std::size_t i = 0; i < link_count; ++i) {
    links_.push_back({description.links[i].name, body_of_link[i],
                      PluckerTransform<double>::fromIsometry(body_T_link[i]).template cast<Scalar>()});
  }
}

}  // namespace kickdyn

// The constructor compiled once where a program says so (as kick_engine.hpp does for the engine): with
// KICKDYN_EXTERN_CORE_DOUBLE or _FLOAT a program takes it from the instance library it links
// (src/precompiled_core.cpp, tests/support/core_instance.cpp; docs/benchmarks.md, "Build and CI time").
#ifdef KICKDYN_EXTERN_CORE_DOUBLE
namespace kickdyn {
extern template class Model<double>;
}  // namespace kickdyn
#endif
#ifdef KICKDYN_EXTERN_CORE_FLOAT
namespace kickdyn {
extern template class Model<float>;
}  // namespace kickdyn
#endif
