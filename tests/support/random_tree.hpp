/// @file random_tree.hpp
/// Seeded random robot descriptions of several shapes for the model and dynamics tests: chains, stars, binary trees,
/// "humanoids" (chains hanging off one body) and random recursive trees, with fixed joints, massless links, random
/// axes, joint placements and physical inertias, and optionally a mimic joint.
#pragma once

#include "kickdyn/model/robot_description.hpp"

#include <algorithm>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

namespace kickdyn::test {

enum class TreeShape { Chain, Star, Binary, Humanoid, RandomRecursive };

inline const char* treeShapeName(TreeShape shape) {
  switch (shape) {
    case TreeShape::Chain: return "chain";
    case TreeShape::Star: return "star";
    case TreeShape::Binary: return "binary";
    case TreeShape::Humanoid: return "humanoid";
    case TreeShape::RandomRecursive: return "random";
  }
  return "unknown";
}

struct RandomTreeOptions {
  TreeShape shape = TreeShape::RandomRecursive;
  int links = 8;                 ///< number of links (joints = links − 1)
  double fixed_probability = 0.2;     ///< a joint is fixed with this probability
  double massless_probability = 0.15;  ///< a link (other than the first) has no mass
  bool with_mimic = false;       ///< make the last revolute joint mimic the first (multiplier −0.7, offset 0.2)
  /// Joint frames are random signed permutations of their parent link's axes and joint axes random ±e_k, as in
  /// robots built from axis-aligned joints (the NAO's legs and arms); the link inertias stay general.
  bool axis_aligned = false;
};

/// A description rooted at "link0"; link i is "link<i>", the joint into it "joint<i>".
inline RobotDescription randomTree(std::uint32_t seed, const RandomTreeOptions& options) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto randomVector = [&] { return Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)); };
  auto randomRotation = [&] {
    Eigen::Quaterniond quaternion(uniform(rng), uniform(rng), uniform(rng), uniform(rng));
    if (quaternion.norm() < 1e-3) {
      quaternion = Eigen::Quaterniond::Identity();
    }
    return quaternion.normalized().toRotationMatrix();
  };

  RobotDescription robot;
  robot.name = std::string("random_") + treeShapeName(options.shape) + "_" + std::to_string(seed);
  for (int i = 0; i < options.links; ++i) {
    LinkDescription link;
    link.name = "link" + std::to_string(i);
    if (i == 0 || unit(rng) >= options.massless_probability) {
      link.mass = 0.1 + unit(rng);
      link.com = 0.1 * randomVector();
      // Principal moments from non-negative second moments satisfy the triangle inequality.
      const Eigen::Vector3d second(0.001 + 0.01 * unit(rng), 0.001 + 0.01 * unit(rng), 0.001 + 0.01 * unit(rng));
      const Eigen::Vector3d principal(second(1) + second(2), second(0) + second(2), second(0) + second(1));
      const Eigen::Matrix3d r = randomRotation();
      link.inertia_about_com = r * principal.asDiagonal() * r.transpose();
      link.inertia_about_com = 0.5 * (link.inertia_about_com + link.inertia_about_com.transpose()).eval();
    }
    robot.links.push_back(link);
  }
  for (int i = 1; i < options.links; ++i) {
    int parent = 0;
    switch (options.shape) {
      case TreeShape::Chain: parent = i - 1; break;
      case TreeShape::Star: parent = 0; break;
      case TreeShape::Binary: parent = (i - 1) / 2; break;
      case TreeShape::Humanoid: parent = (i <= 4) ? 0 : i - 4; break;
      case TreeShape::RandomRecursive: parent = std::uniform_int_distribution<int>(0, i - 1)(rng); break;
    }
    JointDescription joint;
    joint.name = "joint" + std::to_string(i);
    joint.parent = "link" + std::to_string(parent);
    joint.child = "link" + std::to_string(i);
    joint.type = unit(rng) < options.fixed_probability ? JointType::Fixed : JointType::Revolute;
    joint.parent_T_joint.linear() = randomRotation();
    joint.parent_T_joint.translation() = 0.2 * randomVector();
    joint.axis = randomVector().normalized();
    if (options.axis_aligned) {
      std::vector<int> order{0, 1, 2};
      std::shuffle(order.begin(), order.end(), rng);
      Eigen::Matrix3d permutation = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) {
        permutation(order[static_cast<std::size_t>(k)], k) = unit(rng) < 0.5 ? -1.0 : 1.0;
      }
      if (permutation.determinant() < 0) {
        permutation.col(2) *= -1.0;
      }
      joint.parent_T_joint.linear() = permutation;
      joint.axis = (unit(rng) < 0.5 ? -1.0 : 1.0) * Eigen::Vector3d::Unit(std::uniform_int_distribution<int>(0, 2)(rng));
    }
    robot.joints.push_back(joint);
  }
  if (options.with_mimic) {
    std::vector<std::size_t> revolute;
    for (std::size_t j = 0; j < robot.joints.size(); ++j) {
      if (robot.joints[j].type == JointType::Revolute) {
        revolute.push_back(j);
      }
    }
    if (revolute.size() < 2) {
      robot.joints[0].type = JointType::Revolute;
      robot.joints.back().type = JointType::Revolute;
      revolute = {0, robot.joints.size() - 1};
    }
    robot.joints[revolute.back()].mimic = MimicDescription{robot.joints[revolute.front()].name, -0.7, 0.2};
  }
  robot.validate();
  return robot;
}

/// Seeded random joint motion: q ∈ U[−π, π], q̇ ∈ U[−3, 3]·scale, q̈ ∈ U[−30, 30]·scale.
struct RandomMotion {
  Eigen::VectorXd q, qd, qdd;
};

inline RandomMotion randomMotion(std::uint32_t seed, Eigen::Index n, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  RandomMotion motion{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    motion.q(i) = 3.14159 * uniform(rng);
    motion.qd(i) = 3.0 * scale * uniform(rng);
    motion.qdd(i) = 30.0 * scale * uniform(rng);
  }
  return motion;
}

}  // namespace kickdyn::test
