// COM Jacobian against central differences; Wenk & Röfer's COM IK on the NAO standing on one foot: demanded COM
// positions over a grid inside the support sole, kick foot and torso checked by independent forward kinematics,
// left/right mirror, iteration bound, unreachable and invalid demands.
#include <catch2/catch.hpp>

#include "kickdyn/kinematics/com.hpp"
#include "kickdyn/kinematics/com_ik.hpp"
#include "kickdyn/kinematics/com_jacobian.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/robots/nao.hpp"
#include "support/approx.hpp"
#include "support/central_difference.hpp"
#include "support/random_tree.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

using kickdyn::Status;
using kickdyn::nao::ComIk;
using kickdyn::nao::ComIkDemand;
using kickdyn::nao::ComIkResult;
using kickdyn::nao::ComIkSettings;
using kickdyn::nao::Side;
using kickdyn::test::IsApprox;

namespace {

template <typename Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

template <typename Scalar>
constexpr bool kDouble = std::is_same<Scalar, double>::value;

/// The NAO standing on one sole, with a bent-knee stance as the start of every solve.
template <typename Scalar>
struct Stance {
  explicit Stance(Side support)
      : description(kickdyn::nao::description(kickdyn::nao::Version::V5)),
        model(description, support == Side::Left ? "l_sole" : "r_sole"),
        workspace(model),
        q(VectorX<Scalar>::Zero(model.numCoordinates())) {
    auto set = [&](const std::string& joint, double value) {
      q(*model.coordinateIndex(joint)) = static_cast<Scalar>(value);
    };
    for (const char* side : {"L", "R"}) {
      const std::string s(side);
      set(s + "HipPitch", -0.4);
      set(s + "KneePitch", 0.8);
      set(s + "AnklePitch", -0.4);
      set(s + "ShoulderPitch", 1.4);
      set(s + "ShoulderRoll", s == "L" ? 0.2 : -0.2);
    }
    REQUIRE(kickdyn::computeForwardKinematics(model, workspace, q) == Status::Ok);
    kick_sole = model.requireLink(support == Side::Left ? "r_sole" : "l_sole");
    torso = model.requireLink("torso");
    start_com = kickdyn::centerOfMass(model, workspace);
    start_kick = kickdyn::linkPose(model, workspace, kick_sole);
  }

  /// The kick foot lifted by 2 cm from where the stance puts it; the torso upright; the COM at `com_xy` and the
  /// stance's height.
  ComIkDemand<Scalar> demand(Scalar x, Scalar y) const {
    ComIkDemand<Scalar> d;
    d.com << x, y, start_com.z();
    d.sole_X_kick_sole = start_kick;
    d.sole_X_kick_sole.rotation.setIdentity();
    d.sole_X_kick_sole.translation.z() = Scalar(0.02);
    return d;
  }

  kickdyn::RobotDescription description;
  kickdyn::Model<Scalar> model;
  kickdyn::Workspace<Scalar> workspace;
  VectorX<Scalar> q;
  Eigen::Index kick_sole = 0;
  Eigen::Index torso = 0;
  Eigen::Matrix<Scalar, 3, 1> start_com;
  kickdyn::PluckerTransform<Scalar> start_kick;
};

template <typename Scalar>
Scalar positionTolerance() {
  return kDouble<Scalar> ? Scalar(1e-9) : Scalar(1e-4);
}

}  // namespace

TEMPLATE_TEST_CASE("COM Jacobian matches central differences", "[kinematics][com_ik]", float, double) {
  const TestType h = kDouble<TestType> ? TestType(1e-6) : TestType(1e-2);
  const TestType tolerance = kDouble<TestType> ? TestType(1e-8) : TestType(5e-4);
  auto check = [&](const kickdyn::Model<TestType>& model, const VectorX<TestType>& q) {
    kickdyn::Workspace<TestType> workspace(model);
    kickdyn::CenterOfMassJacobian<TestType> jacobian(model);
    REQUIRE(kickdyn::computeCenterOfMassJacobian(model, workspace, q, jacobian) == Status::Ok);
    auto com = [&](const VectorX<TestType>& angles) {
      Eigen::Matrix<TestType, 3, 1> c;
      REQUIRE(kickdyn::computeCenterOfMass(model, workspace, angles, c) == Status::Ok);
      return VectorX<TestType>(c);  // dynamic: GCC 12 warns falsely (array-bounds) on a float Vector3 here
    };
    const auto numeric = kickdyn::test::centralDifferenceJacobian(com, q, h);
    CHECK_THAT(jacobian.dcom_dq, IsApprox(numeric, tolerance));
  };
  // The NAO on its left sole, coupled HipYawPitch (its column gathers both hips).
  const auto nao = kickdyn::nao::description(kickdyn::nao::Version::V6);
  const kickdyn::Model<TestType> nao_model(nao, "l_sole");
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    check(nao_model, kickdyn::test::randomMotion(seed, nao_model.numCoordinates(), 0.5).q.template cast<TestType>());
  }
  // Random trees with mimic joints, coupled and independent.
  kickdyn::test::RandomTreeOptions options;
  options.shape = kickdyn::test::TreeShape::Humanoid;
  options.links = 12;
  options.with_mimic = true;
  const auto tree = kickdyn::test::randomTree(9, options);
  for (auto mimic : {kickdyn::MimicHandling::Coupled, kickdyn::MimicHandling::Independent}) {
    const kickdyn::Model<TestType> model(tree, "link7", mimic);
    check(model, kickdyn::test::randomMotion(4, model.numCoordinates(), 1.0).q.template cast<TestType>());
  }
}

TEMPLATE_TEST_CASE("COM IK reaches demanded COM positions over the support sole", "[kinematics][com_ik]", float,
                   double) {
  for (Side support : {Side::Left, Side::Right}) {
    Stance<TestType> stance(support);
    ComIk<TestType> solver(stance.description, stance.model);
    const TestType side = support == Side::Left ? TestType(1) : TestType(-1);
    int worst_iterations = 0;
    for (TestType x : {TestType(-0.02), TestType(0), TestType(0.02), TestType(0.04)}) {
      // From the sole's inner half to its centre line: further out, the kick foot 10 cm beside the support foot
      // would need more AnkleRoll than the NAO has (the kick leg then reports Unreachable, tested below).
      for (TestType y : {TestType(-0.025), TestType(-0.0125), TestType(0)}) {
        const ComIkDemand<TestType> demand = stance.demand(x, side * y);
        VectorX<TestType> q = stance.q;
        ComIkResult<TestType> result;
        REQUIRE(solver.solve(stance.model, stance.workspace, demand, q, result) == Status::Ok);
        CHECK(result.status == Status::Ok);
        CHECK(result.iterations <= solver.settings().max_iterations);
        worst_iterations = std::max(worst_iterations, result.iterations);
        // Independent check: a fresh workspace and the model's forward kinematics.
        kickdyn::Workspace<TestType> check(stance.model);
        REQUIRE(kickdyn::computeForwardKinematics(stance.model, check, q) == Status::Ok);
        const Eigen::Matrix<TestType, 3, 1> com = kickdyn::centerOfMass(stance.model, check);
        CHECK_THAT(com, IsApprox(demand.com, positionTolerance<TestType>()));
        const TestType exact = TestType(16) * Eigen::NumTraits<TestType>::epsilon();
        CHECK_THAT(result.com, IsApprox(com, exact));  // the returned iterate's COM, its poses in the workspace
        CHECK_THAT(kickdyn::centerOfMass(stance.model, stance.workspace), IsApprox(com, exact));
        const auto torso = kickdyn::linkPose(stance.model, check, stance.torso);
        CHECK_THAT(torso.rotation, IsApprox(demand.sole_R_torso, 10 * positionTolerance<TestType>()));
        // The kick foot keeps its demanded pose: upright torso on a flat support foot leaves HipYawPitch at 0, so
        // even the heading is met.
        const auto kick = kickdyn::linkPose(stance.model, check, stance.kick_sole);
        CHECK_THAT(kick.translation, IsApprox(demand.sole_X_kick_sole.translation, positionTolerance<TestType>()));
        CHECK_THAT(kick.rotation, IsApprox(demand.sole_X_kick_sole.rotation, 10 * positionTolerance<TestType>()));
        CHECK(result.kick_position_error <= positionTolerance<TestType>());
        CHECK(q.allFinite());
      }
    }
    // Newton on the exact closed-chain Jacobian: a few steps for up to 5 cm of COM travel.
    CHECK(worst_iterations <= 8);
  }
}

TEMPLATE_TEST_CASE("COM IK keeps the kick foot on a tilted, turned torso demand", "[kinematics][com_ik]", float,
                   double) {
  Stance<TestType> stance(Side::Left);
  ComIk<TestType> solver(stance.description, stance.model);
  ComIkDemand<TestType> demand = stance.demand(TestType(0.01), TestType(0.005));
  demand.sole_R_torso = (Eigen::AngleAxis<TestType>(TestType(0.1), Eigen::Matrix<TestType, 3, 1>::UnitZ()) *
                         Eigen::AngleAxis<TestType>(TestType(0.05), Eigen::Matrix<TestType, 3, 1>::UnitY()))
                            .toRotationMatrix();
  VectorX<TestType> q = stance.q;
  ComIkResult<TestType> result;
  REQUIRE(solver.solve(stance.model, stance.workspace, demand, q, result) == Status::Ok);
  kickdyn::Workspace<TestType> check(stance.model);
  REQUIRE(kickdyn::computeForwardKinematics(stance.model, check, q) == Status::Ok);
  CHECK_THAT(kickdyn::centerOfMass(stance.model, check), IsApprox(demand.com, positionTolerance<TestType>()));
  // A turned torso needs HipYawPitch ≠ 0, which the kick leg shares: its sole position and normal are met, its
  // heading turns, and the result says by how much.
  const auto kick = kickdyn::linkPose(stance.model, check, stance.kick_sole);
  CHECK_THAT(kick.translation, IsApprox(demand.sole_X_kick_sole.translation, positionTolerance<TestType>()));
  CHECK_THAT(kick.rotation.col(2).eval(),
             IsApprox(demand.sole_X_kick_sole.rotation.col(2).eval(), 10 * positionTolerance<TestType>()));
  const TestType heading = std::atan2(kick.rotation(1, 0), kick.rotation(0, 0));
  CHECK(result.kick_heading_error == Approx(std::abs(heading)).margin(1e-4));
  CHECK(result.kick_heading_error > TestType(0.01));
}

TEMPLATE_TEST_CASE("COM IK with the kick heading as task: the kick sole's full pose, the torso's yaw left free",
                   "[kinematics][com_ik]", float, double) {
  for (Side support : {Side::Left, Side::Right}) {
    Stance<TestType> stance(support);
    ComIkSettings<TestType> settings;
    settings.kick_heading_task = true;
    ComIk<TestType> solver(stance.description, stance.model, settings);
    ComIk<TestType> without_task(stance.description, stance.model);
    using Vector3 = Eigen::Matrix<TestType, 3, 1>;
    const TestType side = support == Side::Left ? TestType(1) : TestType(-1);
    // A turned, tilted torso (as in the case above), and a kick sole turned by 0.05 rad under an upright torso:
    // without the task the kick sole's heading is off by 0.30 rad and by the whole 0.05 rad. The COM is 15 mm
    // towards the kick foot, where the kick leg keeps its ankle roll with the hips turned.
    for (int demand_case = 0; demand_case < 2; ++demand_case) {
      ComIkDemand<TestType> demand = stance.demand(TestType(0.01), -side * TestType(0.015));
      if (demand_case == 0) {
        demand.sole_R_torso = (Eigen::AngleAxis<TestType>(side * TestType(0.1), Vector3::UnitZ()) *
                               Eigen::AngleAxis<TestType>(TestType(0.05), Vector3::UnitY()))
                                  .toRotationMatrix();
      } else {
        demand.sole_X_kick_sole.rotation =
            Eigen::AngleAxis<TestType>(side * TestType(0.05), Vector3::UnitZ()).toRotationMatrix();
      }
      VectorX<TestType> q = stance.q;
      ComIkResult<TestType> result;
      REQUIRE(without_task.solve(stance.model, stance.workspace, demand, q, result) == Status::Ok);
      CHECK(result.kick_heading_error > TestType(0.04));
      q = stance.q;
      REQUIRE(solver.solve(stance.model, stance.workspace, demand, q, result) == Status::Ok);
      CHECK(result.kick_heading_error <= 10 * positionTolerance<TestType>());
      CHECK(result.iterations <= 8);  // Newton on the exact Jacobian, the heading row included
      // Independent forward kinematics: COM, the kick sole's whole pose, the torso's tilt; its yaw is what the
      // coupled HipYawPitch leaves (the remaining rotation is about the vertical only).
      kickdyn::Workspace<TestType> check(stance.model);
      REQUIRE(kickdyn::computeForwardKinematics(stance.model, check, q) == Status::Ok);
      CHECK_THAT(kickdyn::centerOfMass(stance.model, check), IsApprox(demand.com, positionTolerance<TestType>()));
      const auto kick = kickdyn::linkPose(stance.model, check, stance.kick_sole);
      CHECK_THAT(kick.translation, IsApprox(demand.sole_X_kick_sole.translation, positionTolerance<TestType>()));
      CHECK_THAT(kick.rotation, IsApprox(demand.sole_X_kick_sole.rotation, 10 * positionTolerance<TestType>()));
      const auto torso = kickdyn::linkPose(stance.model, check, stance.torso);
      const Eigen::Matrix<TestType, 3, 3> remaining = demand.sole_R_torso * torso.rotation.transpose();
      CHECK_THAT(remaining.col(2).eval(), IsApprox(Vector3::UnitZ().eval(), 10 * positionTolerance<TestType>()));
      CHECK(std::abs(std::atan2(remaining(1, 0), remaining(0, 0))) > TestType(0.01));
    }
  }
}

TEMPLATE_TEST_CASE("COM IK: right support is the mirror image of left support", "[kinematics][com_ik]", float,
                   double) {
  Stance<TestType> left(Side::Left);
  Stance<TestType> right(Side::Right);
  ComIk<TestType> left_solver(left.description, left.model);
  ComIk<TestType> right_solver(right.description, right.model);
  VectorX<TestType> q_left = left.q;
  VectorX<TestType> q_right = right.q;
  ComIkResult<TestType> result;
  REQUIRE(left_solver.solve(left.model, left.workspace, left.demand(TestType(0.015), TestType(-0.01)), q_left,
                            result) == Status::Ok);
  REQUIRE(right_solver.solve(right.model, right.workspace, right.demand(TestType(0.015), TestType(0.01)), q_right,
                             result) == Status::Ok);
  const TestType tolerance = kDouble<TestType> ? TestType(1e-7) : TestType(2e-3);
  for (const char* joint : {"HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"}) {
    const std::string name(joint);
    const TestType sign = (name == "HipRoll" || name == "AnkleRoll") ? TestType(-1) : TestType(1);
    for (const char* side : {"L", "R"}) {
      const std::string mirrored = std::string(side) == "L" ? "R" : "L";
      if (name == "HipYawPitch" && std::string(side) == "R") {
        continue;  // RHipYawPitch is the coupled copy, not a coordinate
      }
      const auto index = *left.model.coordinateIndex(std::string(side) + name);
      const auto mirror_index =
          *left.model.coordinateIndex((name == "HipYawPitch" ? std::string("L") : mirrored) + name);
      CHECK(q_right(mirror_index) == Approx(sign * q_left(index)).margin(tolerance));
    }
  }
}

TEMPLATE_TEST_CASE("COM IK respects its iteration bound and returns the best iterate", "[kinematics][com_ik]",
                   float, double) {
  Stance<TestType> stance(Side::Left);
  ComIkSettings<TestType> settings;
  settings.max_iterations = 1;
  settings.max_step = TestType(0.02);  // small steps: one cannot reach the demand
  ComIk<TestType> solver(stance.description, stance.model, settings);
  const auto demand = stance.demand(TestType(0.04), TestType(0.01));
  VectorX<TestType> q = stance.q;
  ComIkResult<TestType> result;
  CHECK(solver.solve(stance.model, stance.workspace, demand, q, result) == Status::NotConverged);
  CHECK(result.iterations == 1);
  REQUIRE(q.allFinite());
  kickdyn::Workspace<TestType> check(stance.model);
  REQUIRE(kickdyn::computeForwardKinematics(stance.model, check, q) == Status::Ok);
  const Eigen::Matrix<TestType, 3, 1> com = kickdyn::centerOfMass(stance.model, check);
  CHECK(result.com_error == Approx((com - demand.com).template head<2>().norm()).margin(1e-6));
  // The reported COM is the returned iterate's, and the solver's workspace holds that iterate's poses.
  const TestType exact = TestType(16) * Eigen::NumTraits<TestType>::epsilon();
  CHECK_THAT(result.com, IsApprox(com, exact));
  CHECK_THAT(kickdyn::centerOfMass(stance.model, stance.workspace), IsApprox(com, exact));
  // Better than where it started.
  CHECK(result.com_error < (stance.start_com - demand.com).template head<2>().norm());
  // Zero iterations only evaluates the start (with the kick leg re-solved).
  settings.max_iterations = 0;
  ComIk<TestType> evaluate_only(stance.description, stance.model, settings);
  q = stance.q;
  CHECK(evaluate_only.solve(stance.model, stance.workspace, demand, q, result) == Status::NotConverged);
  CHECK(result.iterations == 0);
}

TEMPLATE_TEST_CASE("COM IK clamps to the joint limits and reports unreachable kick poses", "[kinematics][com_ik]",
                   float, double) {
  Stance<TestType> stance(Side::Left);
  ComIk<TestType> solver(stance.description, stance.model);
  const auto& support = solver.supportLeg();
  ComIkResult<TestType> result;
  // A COM far in front of the foot cannot be reached: the best iterate stays inside the limits, finite.
  VectorX<TestType> q = stance.q;
  const Status far = solver.solve(stance.model, stance.workspace, stance.demand(TestType(0.3), TestType(0)), q, result);
  CHECK((far == Status::NotConverged || far == Status::Unreachable));
  REQUIRE(q.allFinite());
  for (std::size_t j = 0; j < 6; ++j) {
    const TestType angle = q(*stance.model.coordinateIndex(support.jointNames()[j]));
    CHECK(angle >= support.lowerLimits()(static_cast<Eigen::Index>(j)));
    CHECK(angle <= support.upperLimits()(static_cast<Eigen::Index>(j)));
  }
  // The COM over the sole's outer edge with the kick foot 10 cm beside: the kick leg's AnkleRoll runs out.
  q = stance.q;
  CHECK(solver.solve(stance.model, stance.workspace, stance.demand(TestType(0.01), TestType(0.015)), q, result) ==
        Status::Unreachable);
  CHECK(result.kick_leg_status == Status::Unreachable);
  CHECK(q.allFinite());
  // A kick foot half a metre away: reported, angles clamped and finite.
  auto demand = stance.demand(TestType(0.01), TestType(0));
  demand.sole_X_kick_sole.translation << TestType(0.5), TestType(-0.1), TestType(0.1);
  q = stance.q;
  CHECK(solver.solve(stance.model, stance.workspace, demand, q, result) == Status::Unreachable);
  CHECK(result.kick_leg_status == Status::Unreachable);
  CHECK(result.kick_position_error > TestType(0.1));
  CHECK(q.allFinite());
}

TEMPLATE_TEST_CASE("COM IK with ankle-roll relief: the kick sole rolls where the ankle roll runs out",
                   "[kinematics][com_ik]", float, double) {
  // The kick foot 1 and 3 cm further out than the stance puts it (the COM over the sole's centre line): its plane
  // needs more kick AnkleRoll than the NAO has; with the relief the solve converges, and an independent forward
  // kinematics shows the kick ankle on its demand, the kick sole rolled about its x axis by result.kick_sole_roll,
  // its origin at result.kick_sole_demand.
  for (Side support : {Side::Left, Side::Right}) {
    Stance<TestType> stance(support);
    ComIk<TestType> solver(stance.description, stance.model);
    const TestType side = support == Side::Left ? TestType(1) : TestType(-1);
    for (const TestType out : {TestType(0.01), TestType(0.03)}) {
      ComIkDemand<TestType> demand = stance.demand(TestType(0.01), TestType(0));
      demand.sole_X_kick_sole.translation.y() -= side * out;
      demand.relieve_kick_ankle_roll = true;
      ComIkDemand<TestType> flat = demand;
      flat.relieve_kick_ankle_roll = false;
      VectorX<TestType> q_flat = stance.q;
      ComIkResult<TestType> flat_result;
      CHECK(solver.solve(stance.model, stance.workspace, flat, q_flat, flat_result) == Status::Unreachable);
      VectorX<TestType> q = stance.q;
      ComIkResult<TestType> result;
      REQUIRE(solver.solve(stance.model, stance.workspace, demand, q, result) == Status::Ok);
      CHECK(std::abs(result.kick_sole_roll) > TestType(0.01));
      kickdyn::Workspace<TestType> check(stance.model);
      REQUIRE(kickdyn::computeForwardKinematics(stance.model, check, q) == Status::Ok);
      CHECK_THAT(kickdyn::centerOfMass(stance.model, check), IsApprox(demand.com, positionTolerance<TestType>()));
      const auto kick = kickdyn::linkPose(stance.model, check, stance.kick_sole);
      const TestType foot = solver.kickLeg().footHeight();
      const Eigen::Matrix<TestType, 3, 1> ankle = kick.translation + foot * kick.rotation.col(2);
      const Eigen::Matrix<TestType, 3, 1> demanded_ankle =
          demand.sole_X_kick_sole.translation + foot * demand.sole_X_kick_sole.rotation.col(2);
      CHECK_THAT(ankle, IsApprox(demanded_ankle, 10 * positionTolerance<TestType>()));
      CHECK_THAT(kick.translation, IsApprox(result.kick_sole_demand, 10 * positionTolerance<TestType>()));
      CHECK(result.kick_position_error <= 10 * positionTolerance<TestType>());
      // The angle between the kick sole's normal and the vertical is the roll (the heading turns about the normal).
      const TestType tilt = std::acos(std::min(TestType(1), kick.rotation(2, 2)));
      CHECK(static_cast<double>(tilt) ==
            Approx(std::abs(static_cast<double>(result.kick_sole_roll))).margin(kDouble<TestType> ? 1e-7 : 2e-3));
      // The kick AnkleRoll stays the relief's margin inside its limits.
      const auto& leg = solver.kickLeg();
      const TestType roll = q(*stance.model.coordinateIndex(leg.jointNames()[5]));
      CHECK(roll <= leg.upperLimits()(5) - demand.kick_ankle_roll_relief.margin);
      CHECK(roll >= leg.lowerLimits()(5) + demand.kick_ankle_roll_relief.margin);
    }
  }
}

TEMPLATE_TEST_CASE("COM IK refuses bad input and bad configuration", "[kinematics][com_ik]", float, double) {
  Stance<TestType> stance(Side::Left);
  ComIk<TestType> solver(stance.description, stance.model);
  ComIkResult<TestType> result;
  VectorX<TestType> q = stance.q;
  auto demand = stance.demand(TestType(0), TestType(0));
  demand.com.x() = std::numeric_limits<TestType>::quiet_NaN();
  CHECK(solver.solve(stance.model, stance.workspace, demand, q, result) == Status::InvalidInput);
  CHECK(q == stance.q);
  demand = stance.demand(TestType(0), TestType(0));
  demand.sole_R_torso(0, 1) = TestType(0.5);
  CHECK(solver.solve(stance.model, stance.workspace, demand, q, result) == Status::InvalidInput);
  VectorX<TestType> short_q = VectorX<TestType>::Zero(3);
  CHECK(solver.solve(stance.model, stance.workspace, stance.demand(TestType(0), TestType(0)), short_q, result) ==
        Status::DimensionMismatch);
  // Configuration: torso-rooted or independent-mimic models are refused, as are bad settings.
  const kickdyn::Model<TestType> torso_rooted(stance.description, "torso");
  CHECK_THROWS_WITH((ComIk<TestType>(stance.description, torso_rooted)), Catch::Contains("torso"));
  const kickdyn::Model<TestType> independent(stance.description, "l_sole", kickdyn::MimicHandling::Independent);
  CHECK_THROWS_WITH((ComIk<TestType>(stance.description, independent)), Catch::Contains("Coupled"));
  ComIkSettings<TestType> bad;
  bad.max_iterations = -1;
  CHECK_THROWS_AS((ComIk<TestType>(stance.description, stance.model, bad)), std::invalid_argument);
}
