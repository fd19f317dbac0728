/// @file kick_reach_search.hpp
/// The kick engine's start()-time planning (docs/engine.md, "Starting a kick"): builds the kick-foot trajectory and
/// checks it against what the trajectory's reach sphere does not know — the NAO's joint limits, the stretched knee,
/// the feet colliding, the rolled sole (KickSoleRoll) — by running every sample through the COM IK as the kick phase
/// will; shortens the wind-up and rebuilds while it fails; then re-times the curve so that the predicted joint rates
/// stay within the motors' speeds (segments stretched, the contact speed lowered only where the ball segment itself
/// is too fast).
///
/// Frames and units: the engine's support-sole frame, SI units. The geometry is the right-foot description
/// (KickGeometry), the model and the IK are those of the engine. start()-time code: noexcept, allocation-free
/// (buffers sized at construction), bounded (reach_attempts, joint_rate_attempts).
#pragma once

#include "kickdyn/config.hpp"
#include "kickdyn/engine/engine_config.hpp"
#include "kickdyn/engine/kick_profile.hpp"
#include "kickdyn/engine/support_polygon.hpp"
#include "kickdyn/kick/foot_clearance.hpp"
#include "kickdyn/kick/kick_foot_trajectory.hpp"
#include "kickdyn/kinematics/com_ik.hpp"
#include "kickdyn/kinematics/forward.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/model/workspace.hpp"
#include "kickdyn/robots/nao_feet.hpp"
#include "kickdyn/status.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <tuple>
#include <utility>

namespace kickdyn {

/// What the search needs of the engine (references into it; valid for one start()).
template <typename Scalar>
struct KickReachContext {
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const KickEngineConfig<Scalar>& config;
  const KickProfile<Scalar>& profile;
  const KickGeometry<Scalar>& sided_geometry;  ///< config.geometry for the engine's foot (its start pose)
  const Model<Scalar>& model;
  Workspace<Scalar>& workspace;
  nao::ComIk<Scalar>& ik;
  const VectorX& stance;
  const Eigen::Matrix<Scalar, 3, 1>& stance_com;
  Eigen::Index torso_link;
  Eigen::Index kick_sole_link;
  const std::array<Eigen::Index, 6>& kick_columns;  ///< model coordinates of the kick leg (LegAngles order)
  const VectorX& velocity_limit;                    ///< [rad/s] per coordinate
  Scalar dt;                                        ///< motion cycle [s]
};

/// The COM IK demand of the kick phase with the kick sole at `position` (flat, or allowed to roll per the profile).
template <typename Scalar>
void setKickFootDemand(const KickEngineConfig<Scalar>& config, const KickProfile<Scalar>& profile,
                       const Eigen::Matrix<Scalar, 3, 1>& position, nao::ComIkDemand<Scalar>& demand) noexcept {
  demand.sole_X_kick_sole.rotation.setIdentity();
  demand.sole_X_kick_sole.translation = position;
  demand.relieve_kick_ankle_roll = profile.sole_roll;
  demand.kick_ankle_roll_relief = config.sole_roll.relief;
}

/// The COM IK run to convergence (at most 10 solves) from q; the last result.
template <typename Scalar>
nao::ComIkResult<Scalar> solvePosture(nao::ComIk<Scalar>& ik, const Model<Scalar>& model, Workspace<Scalar>& workspace,
                                      const nao::ComIkDemand<Scalar>& demand,
                                      Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& q) noexcept {
  nao::ComIkResult<Scalar> result;
  for (int i = 0; i < 10; ++i) {
    if (ik.solve(model, workspace, demand, q, result) == Status::Ok) {
      break;
    }
  }
  return result;
}

template <typename Scalar>
class KickReachSearch {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Context = KickReachContext<Scalar>;

  /// Buffers for a model of `coordinates` coordinates.
  explicit KickReachSearch(Eigen::Index coordinates)
      : predicted_(VectorX::Zero(coordinates)),
        reach_q_(VectorX::Zero(coordinates)),
        rate_q_(VectorX::Zero(coordinates)),
        rate_previous_(VectorX::Zero(coordinates)) {}

  using Stretch = typename KickFootTrajectory<Scalar>::Stretch;

  /// Builds `trajectory` for `request` so that its whole kick phase is reachable (buildReachable), then re-times it
  /// while the predicted joint rates exceed joint_rate_scale of the limits (retimeForJointRates). Ok also when the
  /// attempts ran out with the rates still above (jointRateRatio() > 1: the caller decides).
  /// Statuses: the trajectory's, FeetCollide, Unreachable.
  Status plan(const Context& context, const KickRequest<Scalar>& request, KickFootTrajectory<Scalar>& trajectory) noexcept {
    const Status status = buildReachable(context, request, Stretch::Ones(), trajectory);
    return status == Status::Ok ? retimeForJointRates(context, request, trajectory) : status;
  }

  /// How far the strike circle's centre was moved (along the kick direction) for the last planned kick [m].
  Scalar strikeCircleShift() const noexcept { return strike_shift_; }
  /// After Unreachable: the kick-leg joint (LegAngles index; AnkleRoll for a refused sole roll) and the time on the
  /// last tried curve [s]; −1 when the joint limits did not fail.
  int failureJoint() const noexcept { return failure_joint_; }
  Scalar failureTime() const noexcept { return failure_time_; }
  /// The largest predicted joint rate of the planned curve as a fraction of joint_rate_scale · v_max, its
  /// coordinate, the trajectory segment (0 … 4, Δ0 … Δ4) it is in, and whether v was lowered for it.
  Scalar jointRateRatio() const noexcept { return joint_rate_ratio_; }
  Eigen::Index jointRatePeak() const noexcept { return joint_rate_peak_; }
  int jointRatePeakSegment() const noexcept { return joint_rate_peak_segment_; }
  bool speedCappedByJointRates() const noexcept { return speed_capped_; }
  /// The same ratio of the first curve, before any re-timing (the paper's timing for T and v).
  Scalar unretimedJointRateRatio() const noexcept { return unretimed_ratio_; }
  /// The kick sole's closest approach to the support sole while low on the last built curve (flat outline).
  const FootClearance<Scalar>& footClearance() const noexcept { return foot_clearance_; }
  /// The largest |roll| of the kick sole over the samples of the last accepted curve [rad] (KickSoleRoll).
  Scalar maxSoleRoll() const noexcept { return max_sole_roll_; }
  /// The closest approach of the rolled sole's outline to the floor over those samples (rolled samples only) [m].
  Scalar rolledSoleFloorClearance() const noexcept { return rolled_floor_clearance_; }

 private:
  static constexpr int kReachSamples = 45;
  static constexpr int kClearanceSamples = 450;  // 2 ms steps of a 0.9 s kick: ~2 mm of travel at 1 m/s

  /// Builds the trajectory and runs every sample of it through the COM IK as the kick phase will (COM on the target
  /// ZMP, torso leaned, warm-started from the previous sample; the trajectory's reach sphere centred on the kick hip
  /// of that posture): the NAO's hip-pitch, knee and ankle limits bound the wind-up behind the hip more tightly than
  /// the reach sphere. If a kick-leg joint comes within reach_joint_margin of a limit (the ankles only near the ball),
  /// the knee straighter than reach_min_knee_bend, the kick sole (or, with the sole rolling, its ankle) misses its
  /// demand, or a rolled sole fails KickSoleRoll's bounds, the centre of the strike circle (the support hip's x, y
  /// in Fig. 1b) moves along the kick direction until the strike-out point s1 lies reach_shift closer to the ball (a
  /// shorter wind-up) and the curve is rebuilt, at most reach_attempts times. A curve on which the kick sole comes
  /// closer than geometry.foot_clearance to the support sole while lower than geometry.foot_clearance_height is
  /// refused with FeetCollide (foot_clearance.hpp).
  Status buildReachable(const Context& c, const KickRequest<Scalar>& request, const Stretch& stretch,
                        KickFootTrajectory<Scalar>& trajectory) noexcept {
    const KickEngineConfig<Scalar>& config = c.config;
    KickGeometry<Scalar> geometry = c.profile.geometry;
    // The posture of the kick phase: the COM IK's answer for the COM on the target ZMP, the torso leaned, the kick
    // foot at its start.
    predicted_ = c.stance;
    nao::ComIkDemand<Scalar> demand;
    demand.com << c.profile.target_zmp, c.stance_com.z();
    demand.sole_R_torso = c.profile.leanedTorso(Scalar(1));
    setKickFootDemand(config, c.profile, c.sided_geometry.start, demand);
    solvePosture(c.ik, c.model, c.workspace, demand, predicted_);
    computeForwardKinematics(c.model, c.workspace, predicted_);
    const nao::LegIk<Scalar>& leg = c.ik.kickLeg();
    // The reach sphere of the trajectory around the kick hip where this posture puts it (right-foot description).
    geometry.kick_hip = linkPose(c.model, c.workspace, c.torso_link).applyToPoint(leg.hipInTorso());
    if (config.kick_foot == KickFoot::Left) {
      geometry.kick_hip.y() = -geometry.kick_hip.y();
    }
    const nao::Side support_side = config.kick_foot == KickFoot::Right ? nao::Side::Left : nao::Side::Right;
    const nao::Side kick_side = support_side == nao::Side::Left ? nao::Side::Right : nao::Side::Left;
    const auto kick_outline = nao::soleOutline<Scalar>(kick_side);
    const auto support_outline = nao::soleOutline<Scalar>(support_side);
    const Scalar margin = config.reach_joint_margin;
    failure_joint_ = -1;
    for (int attempt = 0; attempt < config.reach_attempts; ++attempt) {
      const Status status = trajectory.build(geometry, request, stretch);
      if (status != Status::Ok) {
        return attempt == 0 ? status : Status::Unreachable;
      }
      if (!(trajectory.duration() <= config.max_kick_duration)) {
        return Status::DurationTooLong;  // stretched beyond the ZMP plan (retimeForJointRates falls back)
      }
      // The kick sole must not pass through the support sole while it is low (both outlines in the support frame,
      // the kick foot keeping the support foot's orientation).
      foot_clearance_ = footClearanceOf(trajectory, kick_outline, support_outline, geometry.foot_clearance_height);
      if (!(foot_clearance_.distance >= geometry.foot_clearance)) {
        return Status::FeetCollide;
      }
      // Every sample through the COM IK as the kick phase will run it: the torso moves to keep the COM while the
      // kick leg swings, which moves the hip relative to the trajectory.
      reach_q_ = predicted_;
      failure_joint_ = -1;
      max_sole_roll_ = Scalar(0);
      rolled_floor_clearance_ = std::numeric_limits<Scalar>::infinity();
      for (int i = 0; i <= kReachSamples && failure_joint_ < 0; ++i) {
        const Scalar t = trajectory.duration() * static_cast<Scalar>(i) / Scalar(kReachSamples);
        Vector3 position, velocity, acceleration;
        trajectory.evaluate(t, position, velocity, acceleration);
        setKickFootDemand(config, c.profile, position, demand);
        const nao::ComIkResult<Scalar> result = solvePosture(c.ik, c.model, c.workspace, demand, reach_q_);
        // The ankles only orient the sole: at a limit during the wind-up and follow-through the foot tilts a little
        // (the position check below bounds how much); near the ball it must be as the contact search assumed.
        const bool near_ball =
            (position.template head<2>() - trajectory.ballReference()).norm() <= geometry.lambda1 / Scalar(2);
        for (std::size_t j = 1; j < (near_ball ? 6 : 4) && failure_joint_ < 0; ++j) {
          const Scalar angle = reach_q_(c.kick_columns[j]);
          const auto k = static_cast<Eigen::Index>(j);
          const Scalar lower = j == 3 ? std::max(leg.lowerLimits()(k) + margin, config.reach_min_knee_bend)
                                      : leg.lowerLimits()(k) + margin;
          if (!(angle >= lower && angle <= leg.upperLimits()(k) - margin)) {
            failure_joint_ = static_cast<int>(j);
          }
        }
        if (failure_joint_ < 0 && !(result.kick_position_error <= config.max_kick_foot_error / Scalar(4))) {
          failure_joint_ = 3;  // beyond the leg's length: the knee
        }
        if (failure_joint_ < 0 && !rolledSoleAcceptable(c, result, position, near_ball, kick_outline, support_outline)) {
          failure_joint_ = 5;  // the ankle roll's limit, relieved by a roll the sole cannot take here
        }
        failure_time_ = t;
      }
      if (failure_joint_ < 0) {
        strike_shift_ = geometry.strike_centre_shift.norm();
        return Status::Ok;
      }
      shortenWindUp(config, trajectory, geometry);
    }
    return Status::Unreachable;
  }

  /// kickFootClearance (foot_clearance.hpp) at kClearanceSamples + 1 times, with the same result (the smallest
  /// distance, at its first sample), but the exact outline distance (400 vertex–edge pairs) only where it can be the
  /// minimum: the kick sole keeps the support sole's orientation, so at offset o the outlines are at least as far
  /// apart as their hulls, i.e. as o from the Minkowski difference D = hull(support) ⊕ −hull(kick), bounded from
  /// below by o's largest distance outside D's edge lines. The low samples are taken in the order of that bound
  /// and the exact distance computed until the bound exceeds the smallest so far (o inside D: the hulls overlap, no
  /// bound). D is built on the first call: the outlines are the engine's feet, the same on every call. The
  /// exhaustive loop was ~85 % of start()'s instructions (docs/benchmarks.md, "start()").
  template <typename Outline>
  FootClearance<Scalar> footClearanceOf(const KickFootTrajectory<Scalar>& trajectory, const Outline& kick_outline,
                                        const Outline& support_outline, Scalar low_height) noexcept {
    if (!minkowski_ready_) {
      std::array<Vector2, std::tuple_size<Outline>::value * std::tuple_size<Outline>::value> differences;
      std::size_t k = 0;
      for (const Vector2& b : support_outline) {
        for (const Vector2& a : kick_outline) {
          differences[k++] = b - a;
        }
      }
      minkowski_ = MinkowskiPolygon::convexHull(differences);
      minkowski_ready_ = true;
    }
    Vector3 position, velocity, acceleration;
    auto sample = [&](int i) {
      const Scalar t = trajectory.duration() * static_cast<Scalar>(i) / static_cast<Scalar>(kClearanceSamples);
      trajectory.evaluate(t, position, velocity, acceleration);
      return t;
    };
    std::size_t low = 0;
    for (int i = 0; i <= kClearanceSamples; ++i) {
      static_cast<void>(sample(i));
      if (position.z() < low_height) {
        const Scalar inside = minkowski_.signedDistance(position.template head<2>());
        clearance_bounds_[low++] = {inside < Scalar(0) ? -inside : -std::numeric_limits<Scalar>::infinity(), i};
      }
    }
    std::sort(clearance_bounds_.begin(), clearance_bounds_.begin() + static_cast<std::ptrdiff_t>(low));
    FootClearance<Scalar> result;
    int first = kClearanceSamples + 1;
    // The bound and the exact distance are computed differently: a little slack for their rounding.
    const Scalar slack = Scalar(1e-6);
    for (std::size_t j = 0; j < low && !(clearance_bounds_[j].first > result.distance + slack); ++j) {
      const int i = clearance_bounds_[j].second;
      const Scalar t = sample(i);
      const Scalar distance = signedPolygonDistance(kick_outline, Vector2(position.template head<2>()), support_outline);
      if (distance < result.distance || (distance == result.distance && i < first)) {
        result.distance = distance;
        result.time = t;
        result.position = position;
        first = i;
      }
    }
    return result;
  }

  /// KickSoleRoll's bounds for the sample whose IK `result` the workspace holds: no roll near the ball, at most
  /// max_roll, and a rolled sole's outline (its 3-D pose from the workspace) at least floor_clearance above the floor
  /// and, while low, geometry.foot_clearance from the support sole (its projection on the floor).
  template <typename Outline>
  bool rolledSoleAcceptable(const Context& c, const nao::ComIkResult<Scalar>& result, const Vector3& position,
                            bool near_ball, const Outline& kick_outline, const Outline& support_outline) noexcept {
    const KickSoleRoll<Scalar>& rules = c.config.sole_roll;
    const Scalar roll = std::abs(result.kick_sole_roll);
    max_sole_roll_ = std::max(max_sole_roll_, roll);
    if (!(roll > rules.near_ball_roll)) {
      return true;
    }
    if (near_ball || !(roll <= rules.max_roll)) {
      return false;
    }
    const PluckerTransform<Scalar> sole = linkPose(c.model, c.workspace, c.kick_sole_link);
    Outline projected;
    Scalar lowest = std::numeric_limits<Scalar>::infinity();
    for (std::size_t i = 0; i < kick_outline.size(); ++i) {
      const Vector3 point = sole.applyToPoint(Vector3(kick_outline[i].x(), kick_outline[i].y(), Scalar(0)));
      lowest = std::min(lowest, point.z());
      projected[i] = point.template head<2>();
    }
    rolled_floor_clearance_ = std::min(rolled_floor_clearance_, lowest);
    if (!(lowest >= rules.floor_clearance)) {
      return false;
    }
    return !(position.z() < c.profile.geometry.foot_clearance_height) ||
           signedPolygonDistance(projected, Vector2::Zero().eval(), support_outline) >=
               c.profile.geometry.foot_clearance;
  }

  /// Moves the strike circle's centre (geometry.strike_centre_shift, right-foot description) along the kick
  /// direction d of the last built curve so that the circle meets the kick line reach_shift closer to the ball than
  /// that curve's s1 (Wenk & Röfer 2014, Fig. 1b): on the line b + λd the circle around c is met behind b at
  /// λ = −w·d − √((w·d)² − ‖w‖² + r²), w = b − c, and moving c by δd moves that λ by δ.
  static void shortenWindUp(const KickEngineConfig<Scalar>& config, const KickFootTrajectory<Scalar>& trajectory,
                            KickGeometry<Scalar>& geometry) noexcept {
    using std::sqrt;
    const Scalar flip = config.kick_foot == KickFoot::Left ? Scalar(-1) : Scalar(1);
    const Vector2 d = trajectory.direction();
    const Vector2 b = trajectory.ballReference();
    const Vector2 centre(geometry.support_hip.x() + geometry.strike_centre_shift.x(),
                         flip * (geometry.support_hip.y() + geometry.strike_centre_shift.y()));
    const Vector2 w = b - centre;
    const Scalar half = w.dot(d);
    const Scalar discriminant = half * half - w.squaredNorm() + geometry.strike_radius * geometry.strike_radius;
    const Scalar s1 = (trajectory.referencePoints().col(1).template head<2>() - b).dot(d);
    Scalar shift = config.reach_shift;
    if (discriminant > Scalar(0)) {
      shift = std::max(shift, s1 + config.reach_shift - (-half - sqrt(discriminant)));
    }
    geometry.strike_centre_shift.x() += shift * d.x();
    geometry.strike_centre_shift.y() += flip * shift * d.y();
  }

  /// Re-times the built curve while the predicted joint rates of its kick phase exceed joint_rate_scale of the
  /// velocity limits (a velocity-limited time scaling, segment by segment). Each trajectory segment Δi has its own
  /// peak ratio ρi (predictJointRates). A segment away from the ball (the lift to s1, the swing from s1 to the ball,
  /// the follow-through to s2, the return) is slowed: its duration is stretched by ρi / kRetimeTarget (the rates in
  /// a segment fall about as its duration grows; its neighbours' shapes change a little, hence the iteration). The
  /// ball segment is timed by the contact speed v (Δ2 = (λ1 + λ2)/v), so its rates scale with v alone: only when it
  /// is too fast is v lowered, v ← v·kRetimeTarget/ρ2, and the free segments the lower v squeezes into T are
  /// stretched back by the next step. A step whose curve fails buildReachable's checks or is not better falls back
  /// to the best curve so far with v alone lowered by its peak ratio. At most joint_rate_attempts rebuilds, the
  /// kicked duration at most max_kick_duration; the curve with the smallest peak is kept (rebuilt if a later one
  /// was refused), so re-timing never refuses a kick the reach check accepted and never makes its rates worse.
  Status retimeForJointRates(const Context& c, const KickRequest<Scalar>& request,
                             KickFootTrajectory<Scalar>& trajectory) noexcept {
    KickRequest<Scalar> retimed = request;
    Stretch stretch = Stretch::Ones();
    speed_capped_ = false;
    predictJointRates(c, trajectory);
    unretimed_ratio_ = joint_rate_ratio_;
    Scalar best_ratio = joint_rate_ratio_;
    Scalar best_speed = request.speed;
    Stretch best_stretch = stretch;
    Eigen::Index best_peak = joint_rate_peak_;
    int best_segment = joint_rate_peak_segment_;
    bool last_is_best = true;
    bool fall_back = false;
    for (int attempt = 0; attempt < c.config.joint_rate_attempts && (fall_back || joint_rate_ratio_ > Scalar(1));
         ++attempt) {
      if (fall_back) {
        // The last step's curve failed a check of buildReachable (a stretched neighbour of the ball segment makes
        // the C² spline swing further past s1 or s2) or was not better: from the best curve, v alone lowered.
        retimed.speed = std::min(retimed.speed, best_speed) * kRetimeTarget / best_ratio;
        stretch = best_stretch;
      } else {
        if (segment_ratio_(2) > Scalar(1)) {
          retimed.speed = std::min(retimed.speed, trajectory.contactSpeed()) * kRetimeTarget / segment_ratio_(2);
        }
        for (Eigen::Index i = 0; i < 5; ++i) {
          if (i != 2 && segment_ratio_(i) > Scalar(1)) {
            stretch(i) *= segment_ratio_(i) / kRetimeTarget;
          }
        }
      }
      const Status rebuilt = buildReachable(c, retimed, stretch, trajectory);
      if (rebuilt != Status::Ok) {
        last_is_best = false;
        fall_back = true;
        continue;
      }
      predictJointRates(c, trajectory);
      last_is_best = joint_rate_ratio_ < best_ratio;
      fall_back = !last_is_best;
      if (last_is_best) {
        best_ratio = joint_rate_ratio_;
        best_speed = retimed.speed;
        best_stretch = stretch;
        best_peak = joint_rate_peak_;
        best_segment = joint_rate_peak_segment_;
      }
    }
    if (!last_is_best) {
      retimed.speed = best_speed;
      const Status status = buildReachable(c, retimed, best_stretch, trajectory);
      if (status != Status::Ok) {
        return status;
      }
    }
    joint_rate_ratio_ = best_ratio;
    joint_rate_peak_ = best_peak;
    joint_rate_peak_segment_ = best_segment;
    speed_capped_ = best_speed < request.speed;
    return Status::Ok;
  }

  /// The predicted joint rates of the kick phase of the built curve: the COM IK at every motion cycle as the kick
  /// phase runs it (COM on the target ZMP, the torso leaned, warm-started from the previous cycle), rates as the
  /// backward differences of successive postures, i.e. of the commands. Sets joint_rate_ratio_ (the largest
  /// |θ̇_i| / (joint_rate_scale · v_max,i)), its coordinate and segment, segment_ratio_ (the largest per
  /// segment, a difference counted in the segment of its interval's middle).
  void predictJointRates(const Context& c, const KickFootTrajectory<Scalar>& trajectory) noexcept {
    nao::ComIkDemand<Scalar> demand;
    demand.com << c.profile.target_zmp, c.stance_com.z();
    demand.sole_R_torso = c.profile.leanedTorso(Scalar(1));
    rate_q_ = predicted_;
    segment_ratio_.setZero();
    joint_rate_ratio_ = Scalar(0);
    joint_rate_peak_ = 0;
    joint_rate_peak_segment_ = 0;
    const auto& knots = trajectory.knots();
    const auto cycles = static_cast<Eigen::Index>(std::ceil(static_cast<double>(trajectory.duration() / c.dt)));
    for (Eigen::Index k = 0; k <= cycles; ++k) {
      const Scalar t = std::min(trajectory.duration(), static_cast<Scalar>(k) * c.dt);
      Vector3 position, velocity, acceleration;
      trajectory.evaluate(t, position, velocity, acceleration);
      setKickFootDemand(c.config, c.profile, position, demand);
      rate_previous_ = rate_q_;
      solvePosture(c.ik, c.model, c.workspace, demand, rate_q_);
      const Scalar middle = t - c.dt / Scalar(2);
      int segment = 0;
      while (segment < 4 && middle >= knots(segment + 1)) {
        ++segment;
      }
      for (Eigen::Index i = 0; i < rate_q_.size(); ++i) {
        const Scalar ratio =
            std::abs(rate_q_(i) - rate_previous_(i)) / (c.dt * c.config.joint_rate_scale * c.velocity_limit(i));
        segment_ratio_(segment) = std::max(segment_ratio_(segment), ratio);
        if (ratio > joint_rate_ratio_) {
          joint_rate_ratio_ = ratio;
          joint_rate_peak_ = i;
          joint_rate_peak_segment_ = segment;
        }
      }
    }
  }

  /// A segment is re-timed to this fraction of the allowed rate: the rates do not fall exactly in proportion (the
  /// C² spline's neighbouring segments change too), and a little room spares rebuilds.
  static constexpr Scalar kRetimeTarget = Scalar(0.97);

  // Minkowski differences of two 20-point outlines: 400 points into the hull buffer (at most 40 corners kept).
  using MinkowskiPolygon = SupportPolygon<Scalar, nao::sole_outline_size * nao::sole_outline_size + 1>;
  MinkowskiPolygon minkowski_;
  bool minkowski_ready_ = false;
  std::array<std::pair<Scalar, int>, kClearanceSamples + 1> clearance_bounds_{};  // (bound, sample) of low samples
  VectorX predicted_;
  VectorX reach_q_;
  VectorX rate_q_, rate_previous_;
  Scalar strike_shift_ = Scalar(0);
  int failure_joint_ = -1;
  Scalar failure_time_ = Scalar(0);
  FootClearance<Scalar> foot_clearance_;
  Scalar joint_rate_ratio_ = Scalar(0);
  Scalar unretimed_ratio_ = Scalar(0);
  Eigen::Matrix<Scalar, 5, 1> segment_ratio_ = Eigen::Matrix<Scalar, 5, 1>::Zero();
  Eigen::Index joint_rate_peak_ = 0;
  int joint_rate_peak_segment_ = 0;
  bool speed_capped_ = false;
  Scalar max_sole_roll_ = Scalar(0);
  Scalar rolled_floor_clearance_ = std::numeric_limits<Scalar>::infinity();
};

}  // namespace kickdyn
