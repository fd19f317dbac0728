/// @file reference_rnea.hpp
/// An independent ground-wrench reference for the dynamics tests: Featherstone's RNEA in body coordinates with
/// explicit 6×6 Plücker matrices (Featherstone 2008, Table 5.1), sharing no code with kickdyn's root-frame pass
/// beyond the model's constant placements and mass properties.
#pragma once

#include "kickdyn/model/model.hpp"
#include "kickdyn/spatial/force.hpp"
#include "kickdyn/spatial/motion.hpp"

#include <vector>

namespace kickdyn::test {

/// (τ; f) the ground exerts on the root body, about the root origin, in root coordinates.
inline Eigen::Matrix<double, 6, 1> referenceGroundWrench(const Model<double>& model, const Eigen::VectorXd& q,
                                                         const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                                                         const Eigen::Vector3d& gravity) {
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  const auto n = static_cast<std::size_t>(model.numBodies());
  std::vector<Matrix6, Eigen::aligned_allocator<Matrix6>> child_X_parent(n, Matrix6::Identity());
  std::vector<Vector6, Eigen::aligned_allocator<Vector6>> v(n, Vector6::Zero()), a(n, Vector6::Zero()),
      f(n, Vector6::Zero());
  Vector6 s;
  s << 0, 0, 1, 0, 0, 0;
  a[0] << 0, 0, 0, -gravity;
  f[0] = model.rootInertia().matrix() * a[0];
  for (std::size_t i = 1; i < n; ++i) {
    const auto& body = model.body(static_cast<Eigen::Index>(i));
    const double theta = body.multiplier * q(body.coordinate) + body.offset;
    const double theta_dot = body.multiplier * qd(body.coordinate);
    const double theta_ddot = body.multiplier * qdd(body.coordinate);
    // parent_X_body = (R_joint Rz(θ), p_joint); the motion transform body ← parent is its inverse.
    const Eigen::Matrix3d r = body.parent_R_joint * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Matrix6 parent_X_body = Matrix6::Zero();
    parent_X_body.topLeftCorner<3, 3>() = r;
    parent_X_body.bottomRightCorner<3, 3>() = r;
    parent_X_body.bottomLeftCorner<3, 3>() = skew(body.parent_p_joint) * r;
    child_X_parent[i] = parent_X_body.inverse();
    const auto parent = static_cast<std::size_t>(body.parent);
    v[i] = child_X_parent[i] * v[parent] + s * theta_dot;
    a[i] = child_X_parent[i] * a[parent] + s * theta_ddot + crossMotionMatrix(v[i]) * s * theta_dot;
    Matrix6 inertia = Matrix6::Zero();
    const Eigen::Vector3d c = body.com;
    inertia.topLeftCorner<3, 3>() = body.inertia_about_com - body.mass * skew(c) * skew(c);
    inertia.topRightCorner<3, 3>() = body.mass * skew(c);
    inertia.bottomLeftCorner<3, 3>() = -body.mass * skew(c);
    inertia.bottomRightCorner<3, 3>() = body.mass * Eigen::Matrix3d::Identity();
    f[i] = inertia * a[i] + crossForceMatrix(v[i]) * inertia * v[i];
  }
  for (std::size_t i = n - 1; i >= 1; --i) {
    f[static_cast<std::size_t>(model.body(static_cast<Eigen::Index>(i)).parent)] += child_X_parent[i].transpose() * f[i];
  }
  return f[0];
}

}  // namespace kickdyn::test
