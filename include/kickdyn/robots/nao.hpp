/// @file nao.hpp
/// The NAO H25 (V5 and V6) as a RobotDescription, with its dimensions, IMU position and motion timing.
///
/// Written by us in SI from public facts (docs/nao_model.md lists every source; keys as there):
///   AL-links  Aldebaran "H25 – Links – V3.3" (link lengths, FootHeight 45.19 mm; V4/V5 identical)
///   AL-mass4  Aldebaran "Masses – V4" (torso mass 1049.56 g; its inertias are about the joint, not used here)
///   AL-imu    Aldebaran "Inertial unit" (gyro / accelerometer positions)
///   AL-dcm, AL-lola  Aldebaran DCM (10 ms) and LoLA (12 ms) cycles
///   URDF5     ros-naoqi nao_description naoV50 URDF (axes, limits in rad, velocity/effort limits, COMs,
///             COM-centred inertias, V5 masses)
///   BH15, BH19, BH25  B-Human code releases 2015/2019/2025 (V5 masses, V6 head, command delay)
///
/// Frames and conventions (docs/conventions.md): x forward, y left, z up, SI units. Rooted at `torso` (Aldebaran's
/// Torso frame, 85 mm above the hip-joint line); URDF link and joint names; the zero pose has the legs straight and
/// the arms pointing forward. Every inertia is about the link's COM in the link frame's axes, as URDF5 stores it
/// (the manufacturer's about-the-joint tables are not used, so no parallel-axis conversion is needed).
/// Hands are fixed and lumped into `l_wrist` / `r_wrist`. Sole frames `l_sole` / `r_sole` are massless links on
/// fixed joints FootHeight = 45.19 mm below the ankle-roll axis (AL-links, BH13/BH25; URDF5's 45.11 mm is the
/// V3.2 value). RHipYawPitch mimics LHipYawPitch (multiplier 1, offset 0): the two are one motor (URDF5, BH25).
///
/// Right side = mirror image (y → −y) of the left: COM y and the inertia products xy, yz change sign, joint
/// origins are mirrored. Right axes are Aldebaran's: pitch axes stay +y, so pitch angles keep their sign; roll and
/// yaw axes stay +x / +z, so a mirrored motion has the opposite angle and the limits are mirrored (negated and
/// swapped); RHipYawPitch turns about (0, 1, 1)/√2 with the same angle as the left. Where Aldebaran's right side is
/// not the mirror we chose: mass properties mirrored from the left (URDF5's right inertias differ slightly, e.g.
/// RBicep), joint limits per URDF5 (only RAnklePitch differs from the mirror: −1.1863..0.932006 rad).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/model/robot_description.hpp"
#include "kickdyn/robots/nao_feet.hpp"

#include <string>
#include <utility>
#include <vector>

namespace kickdyn::nao {

enum class Version { V5, V6 };

/// Link lengths and joint offsets [m] (AL-links; B-Human uses the same for the V6, BH19/BH25 robotDimensions).
namespace dimensions {
inline constexpr double neck_offset_z = 0.1265;      ///< Torso → HeadYaw
inline constexpr double shoulder_offset_y = 0.098;   ///< Torso → LShoulderPitch, y
inline constexpr double shoulder_offset_z = 0.100;   ///< Torso → LShoulderPitch, z
inline constexpr double upper_arm_length = 0.105;    ///< LShoulderRoll → LElbowYaw, x
inline constexpr double elbow_offset_y = 0.015;      ///< LShoulderRoll → LElbowYaw, y
inline constexpr double lower_arm_length = 0.05595;  ///< LElbowRoll → LWristYaw, x
inline constexpr double hand_offset_x = 0.05775;     ///< LWristYaw → hand, x
inline constexpr double hand_offset_z = 0.01231;     ///< LWristYaw → hand, −z
inline constexpr double hip_offset_y = 0.050;        ///< Torso → LHipYawPitch, y
inline constexpr double hip_offset_z = 0.085;        ///< Torso → LHipYawPitch, −z
inline constexpr double thigh_length = 0.100;        ///< LHipPitch → LKneePitch, −z
inline constexpr double tibia_length = 0.1029;       ///< LKneePitch → LAnklePitch, −z
inline constexpr double foot_height = 0.04519;       ///< LAnkleRoll → l_sole, −z (V3.3+)
}  // namespace dimensions

/// Gyroscope position in the Torso frame [m], V5 and V6 (AL-imu, URDF5 `Gyrometer_sensor_fixedjoint`).
template <typename Scalar = double>
Eigen::Matrix<Scalar, 3, 1> gyroPosition() noexcept {
  return Eigen::Matrix<Scalar, 3, 1>(Scalar(-0.008), Scalar(0.006), Scalar(0.029));
}

/// Accelerometer position in the Torso frame [m], V5 and V6 (AL-imu, URDF5 `Accelerometer_sensor_fixedjoint`).
template <typename Scalar = double>
Eigen::Matrix<Scalar, 3, 1> accelerometerPosition() noexcept {
  return Eigen::Matrix<Scalar, 3, 1>(Scalar(-0.008), Scalar(0.00606), Scalar(0.027));
}

/// The low-level motion cycle and the delay from a joint command to the measured joint angle.
struct Timing {
  double motion_cycle = 0.0;      ///< [s] one joint-command / sensor cycle
  int command_delay_cycles = 0;   ///< [cycles] until a commanded angle shows in the measured angle
  double commandDelay() const noexcept { return motion_cycle * static_cast<double>(command_delay_cycles); }  ///< [s]
};

/// V5: DCM cycle 10 ms (AL-dcm; Wenk's engine also runs at 10 ms, BH13), motors answer about 30 ms = 3 cycles
/// late (BH15 §4.1.1.1; Wenk's own buffers assume 4 cycles, BH13 `IndykickEngine.h`).
/// V6: LoLA cycle 12 ms (AL-lola), B-Human's `motionDelay` = 3 cycles ≈ 36 ms (BH25 `jointPlayProvider.cfg`).
inline Timing timing(Version version) noexcept {
  return version == Version::V5 ? Timing{0.010, 3} : Timing{0.012, 3};
}

namespace detail {

inline LinkDescription makeLink(std::string name, double mass, const Eigen::Vector3d& com, double ixx, double iyy,
                            double izz, double ixy, double ixz, double iyz) {
  LinkDescription description;
  description.name = std::move(name);
  description.mass = mass;
  description.com = com;
  description.inertia_about_com << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return description;
}

inline JointDescription makeRevolute(std::string name, std::string parent, std::string child,
                                 const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, double lower,
                                 double upper, double velocity_limit, double effort_limit) {
  JointDescription joint;
  joint.name = std::move(name);
  joint.type = JointType::Revolute;
  joint.parent = std::move(parent);
  joint.child = std::move(child);
  joint.parent_T_joint = Eigen::Translation3d(origin);
  joint.axis = axis.normalized();
  joint.lower = lower;
  joint.upper = upper;
  joint.velocity_limit = velocity_limit;
  joint.effort_limit = effort_limit;
  return joint;
}

inline JointDescription makeFixed(std::string name, std::string parent, std::string child,
                              const Eigen::Vector3d& origin) {
  JointDescription joint;
  joint.name = std::move(name);
  joint.type = JointType::Fixed;
  joint.parent = std::move(parent);
  joint.child = std::move(child);
  joint.parent_T_joint = Eigen::Translation3d(origin);
  return joint;
}

/// "LHip" → "RHip", "l_ankle" → "r_ankle"; central names ("torso") stay.
inline std::string mirroredName(const std::string& name) {
  if (name.rfind("l_", 0) == 0) {
    return "r_" + name.substr(2);
  }
  if (!name.empty() && name[0] == 'L') {
    return "R" + name.substr(1);
  }
  return name;
}

inline Eigen::Matrix3d mirrorY() { return Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal(); }

inline LinkDescription mirroredLink(const LinkDescription& left) {
  LinkDescription right = left;
  right.name = mirroredName(left.name);
  right.com = mirrorY() * left.com;
  right.inertia_about_com = mirrorY() * left.inertia_about_com * mirrorY();
  return right;
}

inline JointDescription mirroredJoint(const JointDescription& left) {
  JointDescription right = left;
  right.name = mirroredName(left.name);
  right.parent = mirroredName(left.parent);
  right.child = mirroredName(left.child);
  right.parent_T_joint.linear() = mirrorY() * left.parent_T_joint.linear() * mirrorY();
  right.parent_T_joint.translation() = mirrorY() * left.parent_T_joint.translation();
  // A reflection maps a rotation about a by θ to one about −M·a by θ (a is an axial vector, det M = −1).
  right.axis = -(mirrorY() * left.axis);
  if (right.axis.sum() < 0.0) {
    // Aldebaran keeps +x / +z for the right roll and yaw joints: same axis, opposite angle, mirrored limits.
    right.axis = -right.axis;
    right.lower = -left.upper;
    right.upper = -left.lower;
  }
  return right;
}

}  // namespace detail

/// The NAO H25 of the given version, rooted at `torso`: 29 links, 24 revolute joints (order: head, left arm,
/// right arm, left leg, right leg, as B-Human's `Joints`), 2 fixed sole joints. V6 differs from V5 only in the
/// head: mass 659.37 g and COM (1.09, 1.46, 57.19) mm (BH19); its inertia is not published and is kept at V5's.
inline RobotDescription description(Version version) {
  using Eigen::Vector3d;
  const auto link = detail::makeLink;  // short local names keep the tables below readable
  const auto revolute = detail::makeRevolute;
  const auto fixed = detail::makeFixed;
  namespace d = dimensions;
  const Vector3d x = Vector3d::UnitX();
  const Vector3d y = Vector3d::UnitY();
  const Vector3d z = Vector3d::UnitZ();
  const Vector3d zero = Vector3d::Zero();
  const bool v6 = version == Version::V6;

  // Masses (URDF5 / BH15 H25V5; torso AL-mass4), COM (URDF5, BH19 for the V6 head), COM-centred inertia (URDF5,
  // link_masses of the facts): name, kg, m, then kg m² as xx, yy, zz, xy, xz, yz.
  const LinkDescription torso = link("torso", 1.04956, Vector3d(-0.00413, 0.0, 0.04342),
                                     0.003084, 0.002884, 0.001592, 1.431e-05, -3.302e-05, -2.708e-05);
  const LinkDescription neck = link("Neck", 0.07842, Vector3d(-0.00001, 0.0, -0.02742),
                                    1.603e-05, 1.704e-05, 5.534e-06, 1.57e-09, 3.163e-09, -5.295e-08);
  const LinkDescription head = link("Head", v6 ? 0.65937 : 0.60533,
                                    v6 ? Vector3d(0.00109, 0.00146, 0.05719) : Vector3d(-0.00112, 0.0, 0.05258),
                                    0.0009578, 0.0008168, 0.000985, 8.788e-06, 5.337e-06, -2.996e-05);
  const std::vector<LinkDescription> left_arm = {
      link("LShoulder", 0.09304, Vector3d(-0.00165, -0.02663, 0.00014),
           1.83e-05, 1.39e-05, 2.019e-05, 2.06e-06, 1.888e-09, -3.666e-07),
      link("LBicep", 0.15777, Vector3d(0.02455, 0.00563, 0.0033),
           8.718e-05, 0.0002747, 0.0002418, -2.534e-05, -1.421e-05, 4.714e-07),
      link("LElbow", 0.06483, Vector3d(-0.02744, 0.0, -0.00014),
           5.596e-06, 2.662e-05, 2.763e-05, 4.21e-09, 2.922e-07, -1.84e-09),
      link("LForeArm", 0.07761, Vector3d(0.02556, 0.00281, 0.00076),
           2.467e-05, 3.838e-05, 3.597e-05, 3.232e-06, 1.582e-06, 1.392e-07),
      link("l_wrist", 0.18533, Vector3d(0.03434, -0.00088, 0.00308),  // wrist and hand together
           6.865e-05, 0.0001358, 0.0001332, 1.155e-07, -2.873e-06, 2.675e-06),
  };
  const std::vector<LinkDescription> left_leg = {
      link("LPelvis", 0.06981, Vector3d(-0.00781, -0.01114, 0.02661),
           2.341e-05, 4.764e-05, 4.97e-05, 1.079e-06, -1.76e-06, 2.761e-06),
      link("LHip", 0.14053, Vector3d(-0.01549, 0.00029, -0.00515),
           2.384e-05, 6.082e-05, 5.437e-05, -6.536e-07, 7.129e-06, -2.141e-07),
      link("LThigh", 0.38968, Vector3d(0.00138, 0.00221, -0.05373),
           0.0005098, 0.0004654, 0.0003011, 2.113e-06, 5.641e-05, -7.91e-06),
      link("LTibia", 0.30142, Vector3d(0.00453, 0.00225, -0.04936),
           0.0004462, 0.0003881, 0.0001855, 3.706e-06, -3.09e-05, 6.02e-06),
      link("LAnklePitch", 0.13416, Vector3d(0.00045, 0.00029, 0.00685),
           3.22e-05, 6.794e-05, 5.483e-05, -8.832e-09, 4.275e-06, 2.848e-07),
      link("l_ankle", 0.17184, Vector3d(0.02542, 0.0033, -0.03239),
           8.729e-05, 0.000353, 0.0004128, 8.719e-06, -2.106e-06, 3.735e-07),
      link("l_sole", 0.0, zero, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
  };

  // Origins (AL-links), axes, limits [rad] and velocity [rad/s] / effort [N m] limits (URDF5).
  const Vector3d hip_yaw_pitch_axis(0.0, 1.0, -1.0);  // 45° in the y–z plane, normalised by makeRevolute()
  const std::vector<JointDescription> head_joints = {
      revolute("HeadYaw", "torso", "Neck", Vector3d(0.0, 0.0, d::neck_offset_z), z, -2.08567, 2.08567, 8.268, 1.547),
      revolute("HeadPitch", "Neck", "Head", zero, y, -0.671952, 0.514872, 7.194, 1.532),
  };
  const std::vector<JointDescription> left_arm_joints = {
      revolute("LShoulderPitch", "torso", "LShoulder", Vector3d(0.0, d::shoulder_offset_y, d::shoulder_offset_z), y,
               -2.08567, 2.08567, 8.268, 1.329),
      revolute("LShoulderRoll", "LShoulder", "LBicep", zero, z, -0.314159, 1.32645, 7.194, 1.7835),
      revolute("LElbowYaw", "LBicep", "LElbow", Vector3d(d::upper_arm_length, d::elbow_offset_y, 0.0), x, -2.08567,
               2.08567, 8.268, 1.547),
      revolute("LElbowRoll", "LElbow", "LForeArm", zero, z, -1.54462, -0.0349066, 7.194, 1.532),
      revolute("LWristYaw", "LForeArm", "l_wrist", Vector3d(d::lower_arm_length, 0.0, 0.0), x, -1.82387, 1.82387,
               24.62, 0.4075),
  };
  const std::vector<JointDescription> left_leg_joints = {
      revolute("LHipYawPitch", "torso", "LPelvis", Vector3d(0.0, d::hip_offset_y, -d::hip_offset_z),
               hip_yaw_pitch_axis, -1.14529, 0.740718, 4.162, 3.348),
      revolute("LHipRoll", "LPelvis", "LHip", zero, x, -0.379435, 0.79046, 4.162, 3.348),
      revolute("LHipPitch", "LHip", "LThigh", zero, y, -1.53589, 0.48398, 6.402, 3.023),
      revolute("LKneePitch", "LThigh", "LTibia", Vector3d(0.0, 0.0, -d::thigh_length), y, -0.0923279, 2.11255, 6.402,
               3.023),
      revolute("LAnklePitch", "LTibia", "LAnklePitch", Vector3d(0.0, 0.0, -d::tibia_length), y, -1.18944, 0.922581,
               6.402, 3.023),
      revolute("LAnkleRoll", "LAnklePitch", "l_ankle", zero, x, -0.397761, 0.768992, 4.162, 3.348),
      fixed("LLeg_effector_fixedjoint", "l_ankle", "l_sole", Vector3d(0.0, 0.0, -d::foot_height)),
  };

  RobotDescription robot;
  robot.name = v6 ? "NAO H25 V6" : "NAO H25 V5";
  robot.links = {torso, neck, head};
  robot.joints = head_joints;
  auto addLimb = [&robot](const std::vector<LinkDescription>& links, const std::vector<JointDescription>& joints,
                          bool mirror) {
    for (const auto& l : links) {
      robot.links.push_back(mirror ? detail::mirroredLink(l) : l);
    }
    for (const auto& j : joints) {
      robot.joints.push_back(mirror ? detail::mirroredJoint(j) : j);
    }
  };
  addLimb(left_arm, left_arm_joints, false);
  addLimb(left_arm, left_arm_joints, true);
  addLimb(left_leg, left_leg_joints, false);
  addLimb(left_leg, left_leg_joints, true);

  for (auto& joint : robot.joints) {
    if (joint.name == "RAnklePitch") {  // Aldebaran's right ankle range is not the mirror (URDF5, BH25)
      joint.lower = -1.1863;
      joint.upper = 0.932006;
    }
    if (joint.name == "RHipYawPitch") {  // one motor drives both hip-yaw-pitch joints (URDF5, BH25)
      joint.mimic = MimicDescription{"LHipYawPitch", 1.0, 0.0};
    }
  }
  return robot;
}

}  // namespace kickdyn::nao
