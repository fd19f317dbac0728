/// @file dynamics_frame.hpp
/// Each body's dynamics frame: the frame in which the wrench-derivative pass keeps the body's motion,
/// its wrench and its subtree sums, with the constant placement and mass properties that pass needs.
///
/// A dynamics frame has its origin at the body frame's origin (on the joint axis) and its z axis along ± the joint
/// axis, so that the joint's motion subspace there is S = (e_z; 0). Its x and y axes are chosen so that, where the
/// joint axis lies along an axis of the parent's dynamics frame, the constant rotation parent_R_frame (at θ = 0) is a
/// cyclic permutation without signs: a vector then moves into or out of the parent's frame with the four products of
/// Rz(θ) alone. Where that needs z opposite to the joint axis, the frame turns by −θ (the sign is folded into
/// multiplier and offset). Where the axis lies in a coordinate plane of the parent's frame (⟂ its axis e_k, as for
/// the NAO's 45° HipYawPitch joints and the torso's children), the frame's x axis is that e_k and parent_R_frame is
/// the cyclic permutation taking x to e_k times a constant rotation Rx(β): a vector moves with Rz(θ), Rx(β) (four
/// products each) and the permutation. Other axes are Oblique and keep the body frame. The root's dynamics frame is the root
/// (sole) frame. SI units; mass properties about the frame origin, in the frame's axes.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/spatial/symmetric_matrix3.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

namespace kickdyn {

/// Where a body's joint axis lies in its parent's dynamics frame; it fixes parent_R_frame.
enum class AxisInParent : unsigned char {
  Z,        ///< along the parent's z: parent_R_frame = 1
  X,        ///< along the parent's x: parent_R_frame = [e_y e_z e_x] (frame x, y, z are the parent's y, z, x)
  Y,        ///< along the parent's y: parent_R_frame = [e_z e_x e_y]
  InYZPlane,  ///< ⟂ the parent's x: parent_R_frame = Rx(β) (frame x = parent x)
  InZXPlane,  ///< ⟂ the parent's y: parent_R_frame = [e_y e_z e_x] Rx(β) (frame x = parent y)
  InXYPlane,  ///< ⟂ the parent's z: parent_R_frame = [e_z e_x e_y] Rx(β) (frame x = parent z)
  Oblique,    ///< elsewhere: parent_R_frame is a general rotation
};

/// The cyclic permutation part of parent_R_frame: Z (none), X or Y; Oblique stays Oblique.
constexpr AxisInParent permutationOf(AxisInParent axis) {
  return axis == AxisInParent::InYZPlane   ? AxisInParent::Z
         : axis == AxisInParent::InZXPlane ? AxisInParent::X
         : axis == AxisInParent::InXYPlane ? AxisInParent::Y
                                           : axis;
}

/// parent_R_frame has the factor Rx(β) (an InYZPlane, InZXPlane or InXYPlane frame).
constexpr bool isTilted(AxisInParent axis) {
  return axis == AxisInParent::InYZPlane || axis == AxisInParent::InZXPlane || axis == AxisInParent::InXYPlane;
}

/// The constant data of one body (index ≥ 1) in its dynamics frame.
template <typename Scalar>
struct DynamicsFrame {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Eigen::Index parent = 0;                           ///< index of the parent body
  AxisInParent axis_in_parent = AxisInParent::Oblique;
  Matrix3 parent_R_frame = Matrix3::Identity();      ///< at θ = 0; exactly the permutation (times Rx(β)) unless Oblique
  /// cos β, sin β, cos 2β, sin 2β of the tilt Rx(β) (InYZPlane, InZXPlane, InXYPlane frames; else β = 0).
  Scalar tilt_cos = Scalar(1);
  Scalar tilt_sin = Scalar(0);
  Scalar tilt_cos2 = Scalar(1);
  Scalar tilt_sin2 = Scalar(0);
  Vector3 parent_p_frame = Vector3::Zero();          ///< the frame origin in the parent's dynamics frame [m]
  bool at_parent_origin = true;                      ///< parent_p_frame is exactly zero
  Eigen::Index coordinate = 0;                       ///< index into q
  /// The frame turns by multiplier·q[coordinate] + offset about its z: the joint's own multiplier and offset, negated
  /// when z is opposite to the joint axis. It is also the factor of the frame's derivative columns (chain rule).
  Scalar multiplier = Scalar(1);
  Scalar offset = Scalar(0);                         ///< [rad]
  /// This is the last body (highest index) driven by its coordinate: a pass from the leaves reaches it first, so it
  /// assigns the coordinate's derivative columns and any other body of that coordinate adds to them.
  bool assigns_columns = true;
  Scalar mass = Scalar(0);                           ///< m [kg]
  Vector3 first_moment = Vector3::Zero();            ///< h = m·c [kg m]
  SymmetricMatrix3<Scalar> rotational_inertia;       ///< J = Ī + m(|c|²·1 − c cᵀ) about the frame origin [kg m²]
  Scalar subtree_mass = Scalar(0);                   ///< this body and all its descendants [kg]

  template <typename NewScalar>
  DynamicsFrame<NewScalar> cast() const {
    DynamicsFrame<NewScalar> frame;
    frame.parent = parent;
    frame.axis_in_parent = axis_in_parent;
    frame.parent_R_frame = parent_R_frame.template cast<NewScalar>();
    frame.tilt_cos = static_cast<NewScalar>(tilt_cos);
    frame.tilt_sin = static_cast<NewScalar>(tilt_sin);
    frame.tilt_cos2 = static_cast<NewScalar>(tilt_cos2);
    frame.tilt_sin2 = static_cast<NewScalar>(tilt_sin2);
    frame.parent_p_frame = parent_p_frame.template cast<NewScalar>();
    frame.at_parent_origin = at_parent_origin;
    frame.coordinate = coordinate;
    frame.multiplier = static_cast<NewScalar>(multiplier);
    frame.offset = static_cast<NewScalar>(offset);
    frame.assigns_columns = assigns_columns;
    frame.mass = static_cast<NewScalar>(mass);
    frame.first_moment = first_moment.template cast<NewScalar>();
    frame.rotational_inertia = rotational_inertia.template cast<NewScalar>();
    frame.subtree_mass = static_cast<NewScalar>(subtree_mass);
    return frame;
  }
};

namespace detail {

/// The dynamics frames of `bodies` (Model's JointBody<double>, in order, index i − 1 for body i). Body frame b_i and
/// dynamics frame d_i differ by the constant rotation b_R_d (the identity for the root): the joint axis in the
/// parent's dynamics frame is a = (b_R_d)_λᵀ parent_R_joint e_z. If a = σ e_k (σ = ±1), d_i is the parent's frame
/// permuted cyclically so that z → e_k, and its angle is σθ. If a_k = 0 for some k, d_i has the axes (e_k, a × e_k, a)
/// in the parent's frame and the angle θ (d_i is b_i turned about the axis by a constant angle); otherwise d_i = b_i.
template <typename JointBodyDouble>
std::vector<DynamicsFrame<double>> buildDynamicsFrames(const std::vector<JointBodyDouble>& bodies) {
  using Matrix3 = Eigen::Matrix3d;
  using Vector3 = Eigen::Vector3d;
  std::vector<DynamicsFrame<double>> frames(bodies.size());
  std::vector<Matrix3, Eigen::aligned_allocator<Matrix3>> body_R_frame(bodies.size() + 1, Matrix3::Identity());
  for (std::size_t n = 0; n < bodies.size(); ++n) {
    const auto& body = bodies[n];
    DynamicsFrame<double>& frame = frames[n];
    const Matrix3& parent_b_R_d = body_R_frame[static_cast<std::size_t>(body.parent)];
    const Vector3 axis = parent_b_R_d.transpose() * body.parent_R_joint.col(2);
    frame.parent = body.parent;
    frame.axis_in_parent = AxisInParent::Oblique;
    frame.parent_R_frame = parent_b_R_d.transpose() * body.parent_R_joint;
    double sign = 1.0;
    for (int k = 0; k < 3; ++k) {
      for (double s : {1.0, -1.0}) {
        if ((axis - s * Vector3::Unit(k)).cwiseAbs().maxCoeff() < 1e-14) {
          // Columns e_{k+1}, e_{k+2}, e_k: a cyclic permutation (determinant +1) taking z to e_k.
          frame.axis_in_parent = k == 0 ? AxisInParent::X : (k == 1 ? AxisInParent::Y : AxisInParent::Z);
          frame.parent_R_frame.setZero();
          frame.parent_R_frame((k + 1) % 3, 0) = 1.0;
          frame.parent_R_frame((k + 2) % 3, 1) = 1.0;
          frame.parent_R_frame(k, 2) = 1.0;
          sign = s;
        }
      }
    }
    if (frame.axis_in_parent == AxisInParent::Oblique) {
      for (int k = 0; k < 3; ++k) {
        if (std::abs(axis(k)) < 1e-14 && frame.axis_in_parent == AxisInParent::Oblique) {
          Vector3 z = axis;
          z(k) = 0.0;
          z.normalize();
          const Vector3 x = Vector3::Unit(k);
          frame.parent_R_frame.col(0) = x;
          frame.parent_R_frame.col(1) = z.cross(x);
          frame.parent_R_frame.col(2) = z;
          frame.axis_in_parent =
              k == 0 ? AxisInParent::InYZPlane : (k == 1 ? AxisInParent::InZXPlane : AxisInParent::InXYPlane);
          // parent_R_frame = Π Rx(β) with Π e_x = e_k: cos β, sin β are the entries of column y at e_{k+1}, e_{k+2}.
          frame.tilt_cos = frame.parent_R_frame((k + 1) % 3, 1);
          frame.tilt_sin = frame.parent_R_frame((k + 2) % 3, 1);
          frame.tilt_cos2 = frame.tilt_cos * frame.tilt_cos - frame.tilt_sin * frame.tilt_sin;
          frame.tilt_sin2 = 2.0 * frame.tilt_cos * frame.tilt_sin;
        }
      }
    }
    // b_R_d of this body (the body frame's axes are parent_R_joint in the parent's body frame); exactly 1 for an
    // oblique axis, where the product would compound its rounding from body to body.
    const Matrix3 b_R_d = frame.axis_in_parent == AxisInParent::Oblique
                              ? Matrix3::Identity()
                              : Matrix3(body.parent_R_joint.transpose() * parent_b_R_d * frame.parent_R_frame);
    body_R_frame[n + 1] = b_R_d;
    frame.parent_p_frame = parent_b_R_d.transpose() * body.parent_p_joint;
    frame.at_parent_origin = body.at_parent_origin;
    frame.coordinate = body.coordinate;
    frame.multiplier = sign * body.multiplier;
    frame.offset = sign * body.offset;
    frame.mass = body.mass;
    const Vector3 com = b_R_d.transpose() * body.com;
    frame.first_moment = body.mass * com;
    const Matrix3 about_com = b_R_d.transpose() * body.inertia_about_com * b_R_d;
    const Matrix3 about_origin =
        about_com + body.mass * (com.squaredNorm() * Matrix3::Identity() - com * com.transpose());
    frame.rotational_inertia = SymmetricMatrix3<double>::fromMatrix(about_origin);
  }
  // Subtree masses and the column-assigning body of each coordinate, children (higher indices) first.
  std::vector<double> subtree_mass(bodies.size() + 1, 0.0);
  std::vector<Eigen::Index> seen;
  for (std::size_t n = bodies.size(); n-- > 0;) {
    DynamicsFrame<double>& frame = frames[n];
    subtree_mass[n + 1] += frame.mass;
    frame.subtree_mass = subtree_mass[n + 1];
    subtree_mass[static_cast<std::size_t>(frame.parent)] += subtree_mass[n + 1];
    frame.assigns_columns = true;
    for (Eigen::Index coordinate : seen) {
      frame.assigns_columns = frame.assigns_columns && coordinate != frame.coordinate;
    }
    seen.push_back(frame.coordinate);
  }
  return frames;
}

}  // namespace detail
}  // namespace kickdyn
