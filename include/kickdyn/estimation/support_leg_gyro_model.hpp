/// @file support_leg_gyro_model.hpp
/// The torso gyro as a measurement of the support leg's joint rates: ω_imu = imu_J_leg(q) · θ̇_leg.
///
/// While the support sole rests flat on the ground it does not rotate, so the angular velocity the gyro measures is
/// the angular velocity of the IMU link relative to the sole, which only the joints on the kinematic path between
/// the two produce: ω = Σ_j s_j k_j a_j θ̇_j over the path's joints j, with a_j the joint axis, k_j its mimic
/// multiplier and s_j = +1 if the joint lies on the IMU's side of the path (it turns the IMU relative to the sole
/// directly), −1 on the sole's side (it turns the sole relative to the IMU). The result is expressed in the IMU
/// link's frame, in which the gyro reports (x, y, z) [rad/s]; where on the link the gyro sits does not matter for
/// an angular velocity. Column i belongs to the i-th configured leg joint (its coordinate). Any Model root works:
/// the axes come from the Model's forward kinematics in the root frame.
///
/// The measurement is not linear in the angles: angleJacobian() gives ∂ω_imu/∂θ_leg at given rates, which an
/// extended Kalman filter needs besides imu_J_leg = ∂ω_imu/∂θ̇_leg. Turning joint j by dθ turns every axis beyond
/// it (seen from the sole) and the IMU frame itself about J_j; in the IMU frame only the axes between the sole and
/// joint j appear to move: ∂ω_imu/∂θ_j = Σ_{i between the sole and j} (J_i × J_j) θ̇_i.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/status.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace kickdyn {

template <typename Scalar, int kLegCoordinates>
class SupportLegGyroModel {
  static_assert(kLegCoordinates > 0, "a support leg has at least one joint");

 public:
  using Jacobian = Eigen::Matrix<Scalar, 3, kLegCoordinates>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  /// The leg between `sole_link` and `imu_link`. `joint_names` must be exactly the revolute joints on that path
  /// (any order; it fixes the column order), each driving a coordinate of its own. Throws std::invalid_argument
  /// naming the offending link or joint otherwise.
  SupportLegGyroModel(const Model<Scalar>& model, const std::string& sole_link, const std::string& imu_link,
                      const std::vector<std::string>& joint_names)
      : sole_link_(model.requireLink(sole_link)), imu_link_(model.requireLink(imu_link)) {
    const std::string where = "kickdyn::SupportLegGyroModel (" + sole_link + " to " + imu_link + "): ";
    if (static_cast<int>(joint_names.size()) != kLegCoordinates) {
      throw std::invalid_argument(where + std::to_string(joint_names.size()) + " joint names given, " +
                                  std::to_string(kLegCoordinates) + " expected");
    }
    const Eigen::Index sole_body = model.links()[static_cast<std::size_t>(sole_link_)].body;
    const Eigen::Index imu_body = model.links()[static_cast<std::size_t>(imu_link_)].body;
    const std::vector<bool> above_sole = ancestorsOrSelf(model, sole_body);
    const std::vector<bool> above_imu = ancestorsOrSelf(model, imu_body);
    std::vector<bool> named(static_cast<std::size_t>(model.numBodies()), false);
    for (int i = 0; i < kLegCoordinates; ++i) {
      const std::string& name = joint_names[static_cast<std::size_t>(i)];
      const auto body = model.bodyOfJoint(name);
      if (!body) {
        throw std::invalid_argument(where + "no revolute joint '" + name + "'");
      }
      const bool imu_side = above_imu[static_cast<std::size_t>(*body)];
      const bool sole_side = above_sole[static_cast<std::size_t>(*body)];
      if (imu_side == sole_side) {
        throw std::invalid_argument(where + "joint '" + name + "' is not on the path between the links");
      }
      const JointBody<Scalar>& joint = model.body(*body);
      for (int k = 0; k < i; ++k) {
        if (coordinates_[static_cast<std::size_t>(k)] == joint.coordinate) {
          throw std::invalid_argument(where + "joint '" + name + "' shares its coordinate with '" +
                                      joint_names[static_cast<std::size_t>(k)] + "'");
        }
      }
      named[static_cast<std::size_t>(*body)] = true;
      // Position along the path from the sole: the sole's side first, deepest (nearest the sole) first, then the
      // IMU's side from the common ancestor down.
      const int depth = depthOf(model, *body);
      path_key_[static_cast<std::size_t>(i)] = sole_side ? -depth : kSideOffset + depth;
      bodies_[static_cast<std::size_t>(i)] = *body;
      coordinates_[static_cast<std::size_t>(i)] = joint.coordinate;
      column_scale_[static_cast<std::size_t>(i)] = (imu_side ? Scalar(1) : Scalar(-1)) * joint.multiplier;
    }
    for (Eigen::Index b = 1; b < model.numBodies(); ++b) {
      const bool on_path = above_imu[static_cast<std::size_t>(b)] != above_sole[static_cast<std::size_t>(b)];
      if (on_path && !named[static_cast<std::size_t>(b)]) {
        throw std::invalid_argument(where + "joint '" + model.body(b).joint_name +
                                    "' on the path is missing from the leg's joint names");
      }
      if (above_imu[static_cast<std::size_t>(b)] || above_sole[static_cast<std::size_t>(b)]) {
        posed_bodies_.push_back(b);  // ascending: each body's parent is the root or listed before it
      }
    }
  }

  /// ∂ω_imu/∂θ_leg [rad/s per rad] at the leg rates `leg_rates` [rad/s], from imu_J_leg at the same angles.
  // Wenk & Röfer 2014, Sect. 3.1 (the gyro measurement, linearised in the angles for the extended filter)
  void angleJacobian(const Jacobian& imu_J_leg,
                     const Eigen::Ref<const Eigen::Matrix<Scalar, kLegCoordinates, 1>>& leg_rates,
                     Jacobian& domega_dtheta) const noexcept {
    for (int j = 0; j < kLegCoordinates; ++j) {
      Eigen::Matrix<Scalar, 3, 1> column = Eigen::Matrix<Scalar, 3, 1>::Zero();
      for (int i = 0; i < kLegCoordinates; ++i) {
        if (path_key_[static_cast<std::size_t>(i)] < path_key_[static_cast<std::size_t>(j)]) {
          column += leg_rates(i) * imu_J_leg.col(i).cross(imu_J_leg.col(j));
        }
      }
      domega_dtheta.col(j) = column;
    }
  }

  /// Coordinate index (into q) of leg joint i.
  Eigen::Index coordinate(int i) const noexcept { return coordinates_[static_cast<std::size_t>(i)]; }
  Eigen::Index soleLink() const noexcept { return sole_link_; }
  Eigen::Index imuLink() const noexcept { return imu_link_; }

  /// imu_J_leg at the joint angles q (all coordinates of the model, rad): ω_imu = imu_J_leg · θ̇_leg [rad/s] in
  /// the IMU frame. Runs the poses of `workspace` for the bodies between the root and the two links only
  /// (computeChainPoses: the other bodies' poses are left as they were). InvalidInput/DimensionMismatch for bad q.
  // Wenk & Röfer 2014, Sect. 3.1 (the gyro as a measurement of the support leg's joint rates)
  Status compute(const Model<Scalar>& model, Workspace<Scalar>& workspace,
                 const Eigen::Ref<const typename Model<Scalar>::VectorX>& q, Jacobian& imu_J_leg) const noexcept {
    const Status status = computeChainPoses(model, workspace, q, posed_bodies_);
    if (status != Status::Ok) {
      return status;
    }
    const Matrix3 root_R_imu = linkPose(model, workspace, imu_link_).rotation;
    for (int i = 0; i < kLegCoordinates; ++i) {
      const auto& body = workspace.bodies[static_cast<std::size_t>(bodies_[static_cast<std::size_t>(i)])];
      imu_J_leg.col(i).noalias() = root_R_imu.transpose() * body.sole_R_body.col(2);
      imu_J_leg.col(i) *= column_scale_[static_cast<std::size_t>(i)];
    }
    return Status::Ok;
  }

 private:
  static constexpr int kSideOffset = 1 << 20;  // larger than any depth

  static int depthOf(const Model<Scalar>& model, Eigen::Index body) {
    int depth = 0;
    while (body > 0) {
      ++depth;
      body = model.body(body).parent;
    }
    return depth;
  }

  static std::vector<bool> ancestorsOrSelf(const Model<Scalar>& model, Eigen::Index body) {
    std::vector<bool> marked(static_cast<std::size_t>(model.numBodies()), false);
    while (body > 0) {
      marked[static_cast<std::size_t>(body)] = true;
      body = model.body(body).parent;
    }
    return marked;
  }

  Eigen::Index sole_link_;
  Eigen::Index imu_link_;
  std::array<Eigen::Index, static_cast<std::size_t>(kLegCoordinates)> bodies_{};
  std::array<Eigen::Index, static_cast<std::size_t>(kLegCoordinates)> coordinates_{};
  std::array<Scalar, static_cast<std::size_t>(kLegCoordinates)> column_scale_{};
  std::array<int, static_cast<std::size_t>(kLegCoordinates)> path_key_{};  // smaller = nearer the sole
  std::vector<Eigen::Index> posed_bodies_;  // the root's descendants on the way to the sole or the IMU link
};

}  // namespace kickdyn
