/// @file mjcf_scene.hpp
/// A MuJoCo scene (MJCF text) written from a RobotDescription: the robot with a free-floating base, simple
/// collision geometry, position servos, coupled (mimic) joints as equality constraints, a floor and a ball.
///
/// Needs no MuJoCo (it only writes text); kickdyn/sim/mujoco_plant.hpp loads it. The scene is the description's
/// own numbers (masses, COMs, COM-centred inertias, joint frames, axes, limits, efforts), so the engine's model and
/// the simulated robot are the same rigid bodies; only what a description does not hold is added here:
///   * collision geometry: a box under each sole (the bounding box of its outline, from the sole plane up to
///     `sole_box_height`) and a capsule from each link's origin to each child joint's origin (skipped where the
///     child carries a sole box); robot geoms collide with the floor and the ball, and the sole boxes also with
///     each other (so a kick foot that scrapes the support foot is a contact, not a pass-through). With
///     `sole_hull_for_ball` the ball meets the prism of the sole outline (a convex mesh, the rounded toe the
///     engine's contact model assumes; `ball_hull_subdivisions` > 1: on the smooth curve through the outline's
///     points, and SoleGeometry::ball_edge adds points to it) instead of the box, which keeps the floor contact;
///   * actuators: one `position` servo per independent revolute joint, torque limited to the joint's effort limit
///     × `torque_scale`; joint damping and armature (MuJoCo 2.2's position servo has no kv). A joint listed in
///     `motors` gets a voltage-driven DC motor instead: the servo's torque limited to the stall torque × gear
///     efficiency (× torque_scale) and the motor's back-EMF as joint damping, slope of its torque–speed line
///     (efficiency × stall torque / no-load speed), so a fast joint has less torque left, as on the robot;
///   * mimic joints: `<equality><joint>` with the mimic's multiplier and offset (stiffened: `coupling_timeconst`,
///     `coupling_impedance`), no actuator of their own; the joint they mimic and its mimics are driven together by
///     one servo on a fixed tendon (the mean of the group's angles, each mimic divided by its multiplier), so the
///     one motor pushes on every joint of the group alike (an actuator on one joint alone drove that leg and pulled
///     the other through the constraint's softness: a mirror asymmetry, docs/simulation.md);
///   * a gyro site at the IMU link's origin; the ball as a free sphere with rolling friction and its own contact
///     softness (`ball_contact_timeconst`, `ball_contact_dampratio`).
/// Units SI, angles in radians (`<compiler angle="radian">`), world z up, gravity −9.81 m/s² along z.
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/model/robot_description.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace kickdyn::sim {

/// A sole: the link whose frame lies on the sole plane and its outline there ((x, y) [m], any order).
struct SoleGeometry {
  std::string link;
  std::vector<Eigen::Vector2d> outline;
  /// More points of the ball's prism only (e.g. a front edge beyond the sole), in the sole frame [m].
  std::vector<Eigen::Vector2d> ball_edge;
};

/// The DC motor behind a joint's gearbox, in the joint's terms: a voltage-limited motor gives
/// τ = τ_stall·η·(u − q̇/ω_0) with the duty u in [−1, 1] (the servo's command), i.e. a torque limit η τ_stall and a
/// damping η τ_stall/ω_0 (back-EMF; electrical time constant neglected).
struct ServoMotor {
  std::string joint;           ///< the driven joint (for a mimic group: the joint the others mimic)
  double stall_torque = 0.0;   ///< [N m] motor stall torque × reduction ratio (before gearbox losses)
  double no_load_speed = 0.0;  ///< [rad/s] motor no-load speed / reduction ratio
};

/// Everything the scene adds to the description. Defaults: a NAO-sized robot on a 1 ms step.
/// MuJoCo's default contact `solref` (time constant [s], damping ratio).
constexpr double kMujocoContactTimeconst = 0.02;
constexpr double kMujocoContactDampratio = 1.0;

struct SceneOptions {
  std::string base_link = "torso";   ///< the link that gets the free joint (the description's root)
  std::string imu_link = "torso";    ///< the gyro's link (site at its origin, its axes)
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();        ///< [m] initial base position in the world
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  std::vector<SoleGeometry> soles;
  double sole_box_height = 0.035;    ///< [m] sole boxes reach this far up: a foot 20 mm up meets the ball centre
  /// The ball meets the prism of each sole's outline (its convex hull, as high as the box) instead of the box, whose
  /// square front corners deflect the ball along the foot's axis where the rounded toe would not (the box still
  /// carries the floor contact).
  bool sole_hull_for_ball = true;
  /// Points per outline edge of that prism: > 1 puts the prism's side on the smooth curve through the outline
  /// points (centripetal Catmull-Rom) instead of its chords, whose corners send a ball off at the faces' normals.
  int ball_hull_subdivisions = 1;
  double capsule_radius = 0.015;     ///< [m] limbs
  double min_capsule_length = 0.005; ///< [m] shorter link-to-joint segments get no capsule
  double timestep = 0.001;           ///< [s]
  double friction = 1.0;             ///< sliding friction of the floor and the soles
  double position_gain = 400.0;      ///< [N m/rad] servo stiffness (assumed, docs/simulation.md)
  double joint_damping = 0.2;        ///< [N m s/rad]
  double armature = 0.001;           ///< [kg m²] reflected rotor inertia per joint
  double coupling_timeconst = 0.002; ///< [s] solref time constant of the mimic equality (MuJoCo's least: 2 steps)
  double coupling_impedance = 0.99;  ///< solimp d0 = dwidth of the mimic equality (MuJoCo's default 0.9/0.95)
  double torque_scale = 1.0;         ///< × each servo's torque limit (effort limit, or η × stall torque)
  std::vector<ServoMotor> motors;    ///< joints with a DC-motor servo (others: effort limit, joint_damping)
  double gear_efficiency = 0.7;      ///< η of the motors' gearboxes (assumed, docs/simulation.md)
  double mass_scale = 1.0;           ///< × every link's mass and inertia
  bool elliptic_cones = true;        ///< friction cone (the ball's roll depends on it, docs/simulation.md)
  bool with_ball = true;
  Eigen::Vector3d ball_position = Eigen::Vector3d(0.15, -0.09, 0.05);  ///< [m] centre in the world
  double ball_radius = 0.05;         ///< [m] SPL ball since 2016: 100 mm
  double ball_mass = 0.044;          ///< [kg] 44 g
  double ball_rolling_friction = 0.0021;  ///< [m] torque/normal force; ≈ 0.3 m/s² rolling deceleration
  /// MuJoCo `solref` (time constant [s], damping ratio) of the ball's contacts, with the feet and the floor alike
  /// (the ball's geom gets solmix 1e9, so its value governs each pair). MuJoCo's default (0.02 s, 1) is critically
  /// damped: the ball does not bounce and a kick is a 40–60 ms push; no source gives the SPL foam ball's
  /// (docs/simulation.md). At the default the scene writes neither attribute. The time constant must be at least
  /// 2 steps.
  double ball_contact_timeconst = kMujocoContactTimeconst;
  double ball_contact_dampratio = kMujocoContactDampratio;
};

namespace detail {

inline std::string numbers(std::initializer_list<double> values) {
  std::string text;
  char buffer[32];
  for (const double value : values) {
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    if (!text.empty()) {
      text += ' ';
    }
    text += buffer;
  }
  return text;
}

inline std::string vec(const Eigen::Vector3d& v) { return numbers({v.x(), v.y(), v.z()}); }

inline std::string quat(const Eigen::Quaterniond& q) { return numbers({q.w(), q.x(), q.y(), q.z()}); }

inline const SoleGeometry* soleOf(const SceneOptions& options, const std::string& link) {
  for (const auto& sole : options.soles) {
    if (sole.link == link) {
      return &sole;
    }
  }
  return nullptr;
}

/// The closed polygon `outline` with `subdivisions` − 1 points added inside each edge on the Catmull-Rom curve
/// through its vertices with centripetal knots (Farin 2002, centripetal parameterisation: no loops or overshoot
/// between unevenly spaced points), i.e. a smooth edge through B-Human's outline points instead of its chords; 1,
/// or a polygon with repeated points: the polygon itself.
inline std::vector<Eigen::Vector2d> smoothOutline(const std::vector<Eigen::Vector2d>& outline, int subdivisions) {
  const std::size_t n = outline.size();
  if (subdivisions <= 1 || n < 3) {
    return outline;
  }
  std::vector<Eigen::Vector2d> curve;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p0 = outline[(i + n - 1) % n];
    const Eigen::Vector2d& p1 = outline[i];
    const Eigen::Vector2d& p2 = outline[(i + 1) % n];
    const Eigen::Vector2d& p3 = outline[(i + 2) % n];
    // Knot spacing by the square root of the chord length (centripetal parametrisation).
    const double t1 = std::sqrt((p1 - p0).norm());
    const double t2 = t1 + std::sqrt((p2 - p1).norm());
    const double t3 = t2 + std::sqrt((p3 - p2).norm());
    if (!(t1 > 0.0 && t2 > t1 && t3 > t2)) {
      return outline;
    }
    for (int k = 0; k < subdivisions; ++k) {
      const double t = t1 + (t2 - t1) * static_cast<double>(k) / static_cast<double>(subdivisions);
      // The curve's pyramid of linear blends between the knots, for the segment p1 → p2.
      const Eigen::Vector2d a1 = ((t1 - t) * p0 + t * p1) / t1;
      const Eigen::Vector2d a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
      const Eigen::Vector2d a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
      const Eigen::Vector2d b1 = ((t2 - t) * a1 + t * a2) / t2;
      const Eigen::Vector2d b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
      curve.push_back(((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1));
    }
  }
  return curve;
}

}  // namespace detail

/// The servo target of a joint that others mimic is its angle plus this (the mean of the mimics' offsets over
/// their multipliers, shared by the group; 0 for the NAO's HipYawPitch and for a joint nobody mimics).
inline double coupledTargetOffset(const RobotDescription& robot, const std::string& joint_name) {
  double sum = 0.0;
  std::size_t count = 1;
  for (const auto& joint : robot.joints) {
    if (joint.type == JointType::Revolute && joint.mimic && joint.mimic->joint == joint_name) {
      sum += joint.mimic->offset / joint.mimic->multiplier;
      ++count;
    }
  }
  return sum / static_cast<double>(count);
}

namespace detail {

class MjcfWriter {
 public:
  MjcfWriter(const RobotDescription& robot, const SceneOptions& options) : robot_(robot), options_(options) {}

  std::string write() {
    robot_.validate();
    if (robot_.findLink(options_.base_link) == nullptr) {
      throw std::invalid_argument("kickdyn::sim::mjcfScene: no base link '" + options_.base_link + "'");
    }
    if (robot_.findLink(options_.imu_link) == nullptr) {
      throw std::invalid_argument("kickdyn::sim::mjcfScene: no IMU link '" + options_.imu_link + "'");
    }
    for (const auto& sole : options_.soles) {
      if (robot_.findLink(sole.link) == nullptr || sole.outline.size() < 3) {
        throw std::invalid_argument("kickdyn::sim::mjcfScene: sole '" + sole.link +
                                    "' names no link or has fewer than 3 outline points");
      }
    }
    if (!(std::isfinite(options_.ball_contact_timeconst) &&
          options_.ball_contact_timeconst >= 2.0 * options_.timestep) ||
        !(std::isfinite(options_.ball_contact_dampratio) && options_.ball_contact_dampratio > 0.0)) {
      throw std::invalid_argument("kickdyn::sim::mjcfScene: the ball's contact time constant must be finite and at "
                                  "least 2 steps, its damping ratio finite and positive");
    }
    if (options_.ball_hull_subdivisions < 1 || options_.ball_hull_subdivisions > 64) {
      throw std::invalid_argument("kickdyn::sim::mjcfScene: ball_hull_subdivisions = " +
                                  std::to_string(options_.ball_hull_subdivisions) + " must be in [1, 64]");
    }
    for (const auto& joint : robot_.joints) {
      if (joint.child == options_.base_link) {
        throw std::invalid_argument("kickdyn::sim::mjcfScene: base link '" + options_.base_link +
                                    "' is not the description's root");
      }
    }
    if (!(options_.timestep > 0.0) || !(options_.position_gain > 0.0) || !(options_.mass_scale > 0.0) ||
        !(options_.torque_scale > 0.0) || !(options_.friction > 0.0) || options_.joint_damping < 0.0 ||
        options_.armature < 0.0 || !(options_.coupling_timeconst >= 2.0 * options_.timestep) ||
        !(options_.coupling_impedance > 0.0 && options_.coupling_impedance < 1.0) ||
        !(options_.gear_efficiency > 0.0 && options_.gear_efficiency <= 1.0)) {
      throw std::invalid_argument("kickdyn::sim::mjcfScene: timestep, gain, mass/torque scale and friction must "
                                  "be positive, damping and armature non-negative, the coupling time constant at least 2 steps, its impedance in (0, 1) and the gear efficiency in (0, 1]");
    }
    for (const auto& motor : options_.motors) {
      const JointDescription* joint = robot_.findJoint(motor.joint);
      if (joint == nullptr || joint->type != JointType::Revolute || joint->mimic || !(motor.stall_torque > 0.0) ||
          !(motor.no_load_speed > 0.0)) {
        throw std::invalid_argument("kickdyn::sim::mjcfScene: motor of '" + motor.joint +
                                    "' names no driven revolute joint or has a non-positive stall torque or speed");
      }
    }
    out_ += "<mujoco model=\"" + robot_.name + "\">\n";
    out_ += "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>\n";
    out_ += "  <option timestep=\"" + numbers({options_.timestep}) + "\" gravity=\"0 0 -9.81\" cone=\"" +
            (options_.elliptic_cones ? "elliptic" : "pyramidal") + "\" integrator=\"Euler\"/>\n";
    out_ += "  <size njmax=\"500\" nconmax=\"200\"/>\n";
    writeSoleMeshes();
    out_ += "  <worldbody>\n";
    out_ += "    <light pos=\"0 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n";
    out_ += "    <geom name=\"floor\" type=\"plane\" size=\"5 5 0.1\" contype=\"0\" conaffinity=\"1\" condim=\"3\" "
            "rgba=\"0.25 0.55 0.25 1\" friction=\"" + numbers({options_.friction, 0.005, 0.0001}) + "\"/>\n";
    writeBody(options_.base_link, nullptr, 2);
    if (options_.with_ball) {
      out_ += "    <body name=\"ball\" pos=\"" + vec(options_.ball_position) + "\">\n";
      out_ += "      <freejoint name=\"ball\"/>\n";
      const double r = options_.ball_radius;
      const double inertia = 2.0 / 3.0 * options_.ball_mass * r * r;  // a thin foam shell
      out_ += "      <inertial pos=\"0 0 0\" mass=\"" + numbers({options_.ball_mass}) + "\" diaginertia=\"" +
              numbers({inertia, inertia, inertia}) + "\"/>\n";
      out_ += "      <geom name=\"ball\" type=\"sphere\" size=\"" + numbers({r}) +
              "\" contype=\"1\" conaffinity=\"2\" condim=\"6\" rgba=\"1 0.45 0 1\" friction=\"" +
              numbers({options_.friction, 0.005, options_.ball_rolling_friction}) + "\"" + ballSoftness() + "/>\n";
      out_ += "    </body>\n";
    }
    out_ += "  </worldbody>\n";
    writeCoupling();
    writeActuators();
    out_ += "  <sensor>\n    <gyro name=\"gyro\" site=\"imu\"/>\n  </sensor>\n";
    out_ += "</mujoco>\n";
    return out_;
  }

 private:
  /// The ball geom's solref and solmix, or nothing at MuJoCo's default (the scene then as it was before the option).
  std::string ballSoftness() const {
    if (options_.ball_contact_timeconst == kMujocoContactTimeconst &&
        options_.ball_contact_dampratio == kMujocoContactDampratio) {
      return {};
    }
    return " solmix=\"1e9\" solref=\"" + numbers({options_.ball_contact_timeconst, options_.ball_contact_dampratio}) +
           "\"";
  }

  void writeBody(const std::string& link_name, const JointDescription* joint, int depth) {
    const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
    const LinkDescription& link = *robot_.findLink(link_name);
    if (joint == nullptr) {
      out_ += indent + "<body name=\"" + link.name + "\" pos=\"" + vec(options_.base_position) + "\" quat=\"" +
              quat(options_.base_orientation) + "\">\n";
      out_ += indent + "  <freejoint name=\"base\"/>\n";
    } else {
      const Eigen::Quaterniond rotation(joint->parent_T_joint.rotation());
      out_ += indent + "<body name=\"" + link.name + "\" pos=\"" + vec(joint->parent_T_joint.translation()) +
              "\" quat=\"" + quat(rotation) + "\">\n";
      if (joint->type == JointType::Revolute) {
        const double back_emf = mimicsOf(joint->name).empty() ? backEmfDamping(joint->name) : 0.0;
        out_ += indent + "  <joint name=\"" + joint->name + "\" type=\"hinge\" axis=\"" +
                vec(joint->axis.normalized()) + "\" range=\"" + numbers({joint->lower, joint->upper}) +
                "\" damping=\"" + numbers({options_.joint_damping + back_emf}) + "\" armature=\"" +
                numbers({options_.armature}) + "\"/>\n";
      }
    }
    if (link.mass > 0.0) {
      const Eigen::Matrix3d& i = link.inertia_about_com;
      const double s = options_.mass_scale;
      out_ += indent + "  <inertial pos=\"" + vec(link.com) + "\" mass=\"" + numbers({s * link.mass}) +
              "\" fullinertia=\"" +
              numbers({s * i(0, 0), s * i(1, 1), s * i(2, 2), s * i(0, 1), s * i(0, 2), s * i(1, 2)}) + "\"/>\n";
    }
    if (link.name == options_.imu_link) {
      out_ += indent + "  <site name=\"imu\" pos=\"0 0 0\"/>\n";
    }
    if (const SoleGeometry* sole = soleOf(options_, link.name)) {
      writeSoleBox(*sole, indent + "  ");
    }
    for (const auto& child : robot_.joints) {
      if (child.parent != link.name) {
        continue;
      }
      const Eigen::Vector3d to = child.parent_T_joint.translation();
      if (to.norm() >= options_.min_capsule_length && soleOf(options_, child.child) == nullptr) {
        out_ += indent + "  <geom type=\"capsule\" size=\"" + numbers({options_.capsule_radius}) +
                "\" rgba=\"0.85 0.85 0.85 1\" fromto=\"" +
                numbers({0.0, 0.0, 0.0, to.x(), to.y(), to.z()}) + "\" contype=\"3\" conaffinity=\"0\"/>\n";
      }
      writeBody(child.child, &child, depth + 1);
    }
    out_ += indent + "</body>\n";
  }

  void writeSoleBox(const SoleGeometry& sole, const std::string& indent) {
    Eigen::Vector2d low = sole.outline.front();
    Eigen::Vector2d high = low;
    for (const auto& point : sole.outline) {
      low = low.cwiseMin(point);
      high = high.cwiseMax(point);
    }
    const Eigen::Vector2d centre = 0.5 * (low + high);
    const Eigen::Vector2d half = 0.5 * (high - low);
    const double half_height = 0.5 * options_.sole_box_height;
    out_ += indent + "<geom name=\"" + sole.link + "\" type=\"box\" pos=\"" +
            numbers({centre.x(), centre.y(), half_height}) + "\" size=\"" +
            numbers({half.x(), half.y(), half_height}) + "\" contype=\"" + (options_.sole_hull_for_ball ? "5" : "7") +
            "\" conaffinity=\"4\" condim=\"3\" "
            "rgba=\"0.3 0.35 0.8 1\" friction=\"" +
            numbers({options_.friction, 0.005, 0.0001}) + "\"/>\n";
    if (options_.with_ball && options_.sole_hull_for_ball) {
      // The outline's prism as a mesh (MuJoCo collides its convex hull); placed at the mesh's own coordinates.
      out_ += indent + "<geom name=\"" + sole.link + "_hull\" type=\"mesh\" mesh=\"" + sole.link +
              "_hull\" contype=\"2\" conaffinity=\"0\" condim=\"3\" rgba=\"0.3 0.35 0.8 0.3\" friction=\"" +
              numbers({options_.friction, 0.005, 0.0001}) + "\"/>\n";
    }
    out_ += indent + "<site name=\"" + sole.link + "\" pos=\"0 0 0\"/>\n";
  }

  /// The sole-outline prisms, one mesh per sole (vertices in the sole frame).
  void writeSoleMeshes() {
    if (!options_.with_ball || !options_.sole_hull_for_ball || options_.soles.empty()) {
      return;
    }
    out_ += "  <asset>\n";
    for (const auto& sole : options_.soles) {
      std::string vertices;
      std::vector<Eigen::Vector2d> edge = smoothOutline(sole.outline, options_.ball_hull_subdivisions);
      edge.insert(edge.end(), sole.ball_edge.begin(), sole.ball_edge.end());
      for (const double z : {0.0, options_.sole_box_height}) {
        for (const auto& point : edge) {
          vertices += (vertices.empty() ? "" : " ") + numbers({point.x(), point.y(), z});
        }
      }
      out_ += "    <mesh name=\"" + sole.link + "_hull\" vertex=\"" + vertices + "\"/>\n";
    }
    out_ += "  </asset>\n";
  }

  void writeCoupling() {
    std::string lines;
    for (const auto& joint : robot_.joints) {
      if (joint.type == JointType::Revolute && joint.mimic) {
        lines += "    <joint joint1=\"" + joint.name + "\" joint2=\"" + joint.mimic->joint + "\" polycoef=\"" +
                 numbers({joint.mimic->offset, joint.mimic->multiplier, 0.0, 0.0, 0.0}) + "\" solref=\"" +
                 numbers({options_.coupling_timeconst, 1.0}) + "\" solimp=\"" +
                 numbers({options_.coupling_impedance, options_.coupling_impedance, 0.001, 0.5, 2.0}) + "\"/>\n";
      }
    }
    if (!lines.empty()) {
      out_ += "  <equality>\n" + lines + "  </equality>\n";
    }
  }

  const ServoMotor* motorOf(const std::string& joint) const {
    for (const auto& motor : options_.motors) {
      if (motor.joint == joint) {
        return &motor;
      }
    }
    return nullptr;
  }

  /// [N m s/rad] the back-EMF slope η τ_stall/ω_0 of the joint's motor, 0 without one.
  double backEmfDamping(const std::string& joint) const {
    const ServoMotor* motor = motorOf(joint);
    return motor == nullptr ? 0.0 : options_.gear_efficiency * motor->stall_torque / motor->no_load_speed;
  }

  /// The joints that mimic `name`.
  std::vector<const JointDescription*> mimicsOf(const std::string& name) const {
    std::vector<const JointDescription*> mimics;
    for (const auto& joint : robot_.joints) {
      if (joint.type == JointType::Revolute && joint.mimic && joint.mimic->joint == name) {
        mimics.push_back(&joint);
      }
    }
    return mimics;
  }

  void writeActuators() {
    std::string tendons;
    std::string actuators;
    for (const auto& joint : robot_.joints) {
      if (joint.type != JointType::Revolute || joint.mimic) {
        continue;
      }
      const ServoMotor* motor = motorOf(joint.name);
      const double limit = motor != nullptr ? options_.gear_efficiency * motor->stall_torque : joint.effort_limit;
      const double effort = std::isfinite(limit) ? limit * options_.torque_scale : std::numeric_limits<double>::max();
      const std::string limits = "kp=\"" + numbers({options_.position_gain}) + "\" forcerange=\"" +
                                 numbers({-effort, effort}) + "\"";
      const auto mimics = mimicsOf(joint.name);
      if (mimics.empty()) {
        actuators += "    <position name=\"" + joint.name + "\" joint=\"" + joint.name + "\" " + limits +
                     " ctrlrange=\"" + numbers({joint.lower, joint.upper}) + "\"/>\n";
        continue;
      }
      // Tendon length = the group's mean angle in the driven joint's terms + coupledTargetOffset(); the one
      // motor's back-EMF acts on it (its rate is the group's common joint rate).
      const double share = 1.0 / static_cast<double>(mimics.size() + 1);
      tendons += "    <fixed name=\"" + joint.name + "_coupled\" damping=\"" +
                 numbers({backEmfDamping(joint.name)}) + "\">\n      <joint joint=\"" + joint.name +
                 "\" coef=\"" + numbers({share}) + "\"/>\n";
      for (const JointDescription* mimic : mimics) {
        tendons += "      <joint joint=\"" + mimic->name + "\" coef=\"" + numbers({share / mimic->mimic->multiplier}) +
                   "\"/>\n";
      }
      tendons += "    </fixed>\n";
      const double offset = coupledTargetOffset(robot_, joint.name);
      actuators += "    <position name=\"" + joint.name + "\" tendon=\"" + joint.name + "_coupled\" " + limits +
                   " ctrlrange=\"" + numbers({joint.lower + offset, joint.upper + offset}) + "\"/>\n";
    }
    if (!tendons.empty()) {
      out_ += "  <tendon>\n" + tendons + "  </tendon>\n";
    }
    out_ += "  <actuator>\n" + actuators + "  </actuator>\n";
  }

  const RobotDescription& robot_;
  const SceneOptions& options_;
  std::string out_;
};

}  // namespace detail

/// The MJCF text of `robot` in its scene. Throws std::invalid_argument for an invalid description (validate()),
/// unknown base/IMU/sole links, a base that is not the root, or non-physical options.
inline std::string mjcfScene(const RobotDescription& robot, const SceneOptions& options) {
  return detail::MjcfWriter(robot, options).write();
}

}  // namespace kickdyn::sim
