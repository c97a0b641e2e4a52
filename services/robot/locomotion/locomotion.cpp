#include "services/robot/locomotion/locomotion.hpp"

#include <cmath>

namespace qs::locomotion {
namespace {

const LocomotionParameters& checked(const LocomotionParameters& p, const model::RobotModel& m) {
  p.validate(m);
  return p;
}

}  // namespace

void LocomotionParameters::validate(const model::RobotModel& model) const {
  gait.validate();
  head.validate();
  fall.validate();
  kick.validate();
  stand_up.validate(model);
}

Locomotion::Locomotion(const model::RobotModel& model, const LocomotionParameters& params)
    : params_(checked(params, model)),
      kinematics_(model),
      geometry_(make_gait_geometry(kinematics_, params.gait)),
      gait_(geometry_, params.gait, &kinematics_),
      head_(model, params.head),
      fall_(params.fall) {
  for (int leg = 0; leg < model::kLegs; ++leg) {
    const Eigen::Vector2d& n = geometry_.neutral[leg];
    const LegSolution s = kinematics_.solve(leg, {n.x(), n.y(), geometry_.ground_z});
    for (int j = 0; j < model::kJointsPerLeg; ++j) stand_[3 * leg + j] = s.q[j];
  }
  command_.legs = stand_;
}

GaitSpec Locomotion::gait_spec(const MotionRequest& r) const {
  using M = MotionRequest::Motion;
  switch (r.motion) {
    case M::kStand:
    case M::kKick:
      return {};
    case M::kWalk:
      return {r.speed < 0.0 ? GaitKind::kBackward : GaitKind::kForward, std::abs(r.speed), 0.0,
              0.0};
    case M::kTurnLeft:
      return {GaitKind::kTurnLeft, std::abs(r.speed), r.turn_radius, 0.0};
    case M::kTurnRight:
      return {GaitKind::kTurnRight, std::abs(r.speed), r.turn_radius, 0.0};
    case M::kRotateCcw:
      return {GaitKind::kRotateCcw, 0.0, 0.0, std::abs(r.rotation_rate), r.rotation_pivot};
    case M::kRotateCw:
      return {GaitKind::kRotateCw, 0.0, 0.0, std::abs(r.rotation_rate), r.rotation_pivot};
  }
  return {};
}

void Locomotion::set_request(const MotionRequest& request) {
  const bool kick = request.motion == MotionRequest::Motion::kKick;
  if (kick && request_.motion != request.motion && !kick_wanted_) {
    kick_wanted_ = true;
    ++kicks_requested_;
  }
  if (kick && kick_wanted_) kick_request_ = request;  // a pending kick follows the ball
  request_ = request;
}

void Locomotion::start_kick(double dt) {
  const bool left = kick_request_.kick_leg == MotionRequest::KickLeg::kFrontLeft;
  const int leg = left ? model::kFrontLeft : model::kFrontRight;
  // from the footholds where the paws stand: the stand footholds, or those of a halted
  // creep (GaitParameters::quick_stand_within); the kick ends on them, as the gait holds them
  GaitGeometry from = geometry_;
  for (int l = 0; l < model::kLegs; ++l) from.neutral[l] = gait_.paws()[l].head<2>();
  const double ball_dy = kick_request_.kick_ball_y - from.neutral[leg].y();
  const double ball_dx = kick_request_.kick_ball_x - from.neutral[leg].x();
  motion_ =
      make_kick(kinematics_, from, leg, params_.kick, ball_dy, ball_dx, kick_request_.kick_angle);
  script_ = Script::kKick;
  motion_.start(command_.legs);
  command_.legs = motion_.step(dt);
  activity_ = Activity::kKick;
  kick_wanted_ = false;
}

void Locomotion::legs_from_gait() {
  for (int leg = 0; leg < model::kLegs; ++leg) {
    const LegSolution s = kinematics_.solve(leg, gait_.paws()[leg]);
    if (!s.reachable) ++unreachable_;
    for (int j = 0; j < model::kJointsPerLeg; ++j) command_.legs[3 * leg + j] = s.q[j];
  }
}

void Locomotion::enter_fallen() {
  if (!recovering_) ++falls_;
  if (kick_wanted_ || activity_ == Activity::kKick) {
    ++kicks_dropped_;
    last_kick_drop_ = KickDrop::kFallen;
    kick_wanted_ = false;
  }
  recovering_ = true;
  activity_ = Activity::kFallen;
  fallen_time_ = 0.0;
  odometry_ = odometry_ * gait_.take_odometry();
  gait_.reset_to_stand();
}

const JointCommand& Locomotion::tick(double dt,
                                     const std::optional<Eigen::Vector3d>& accelerometer) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    ++rejected_;
    return command_;
  }
  if (accelerometer && !fall_.update(*accelerometer, dt)) ++rejected_;
  if (!fall_.fallen()) recovering_ = false;
  // a fall pre-empts the gait and the kick; a failed stand-up is tried again
  const bool down =
      params_.fall_recovery && fall_.fallen() && fall_.tilt() > params_.fall.upright_tilt;
  if (down && (activity_ == Activity::kGait || activity_ == Activity::kKick)) enter_fallen();

  switch (activity_) {
    case Activity::kGait:
      // a pending kick holds the gait to the stand, whatever was asked for since
      gait_.request(kick_wanted_ ? GaitSpec{} : gait_spec(request_),
                    kick_wanted_ || request_.quick_stand);
      if (kick_wanted_ && gait_.pattern().kind() == GaitKind::kStand && !gait_.pending()) {
        start_kick(dt);
        break;
      }
      gait_.step(dt);
      legs_from_gait();
      break;
    case Activity::kKick:
      command_.legs = motion_.step(dt);
      if (motion_.done()) {
        ++kicks_;
        activity_ = Activity::kGait;
      }
      break;
    case Activity::kFallen: {
      fallen_time_ += dt;
      const FallSide side = fall_.side();
      if (!fall_.fallen()) {
        // upright again without help: back to the stand
        motion_ = make_move("recover", stand_, params_.recover_time);
        script_ = Script::kRecover;
      } else if (fallen_time_ < params_.fall_settle_time) {
        break;
      } else if (side == FallSide::kLeft || side == FallSide::kRight) {
        motion_ = make_stand_up(side, stand_, params_.stand_up);
        script_ = Script::kStandUp;
        ++stand_up_attempts_;
      } else if (side == FallSide::kUpsideDown) {
        motion_ = make_roll_over(stand_, params_.stand_up);
        script_ = Script::kRollOver;
        ++stand_up_attempts_;
      } else {
        // standing on the trunk's front or rear end: topple it, then what it lies on decides
        motion_ = make_tip_over(side, stand_, params_.stand_up);
        script_ = Script::kTipOver;
        ++stand_up_attempts_;
      }
      motion_.start(command_.legs);
      activity_ = Activity::kStandUp;
      break;
    }
    case Activity::kStandUp:
      command_.legs = motion_.step(dt);
      if (motion_.done() && (script_ == Script::kRollOver || script_ == Script::kTipOver)) {
        // now on a side, the back or the belly: settle, then what it lies on decides
        activity_ = Activity::kFallen;
        fallen_time_ = 0.0;
      } else if (motion_.done()) {
        gait_.reset_to_stand();
        activity_ = Activity::kGait;
      }
      break;
  }

  // the head follows the request while walking or kicking, and is held straight otherwise
  const bool looking = activity_ == Activity::kGait || activity_ == Activity::kKick;
  head_.step(dt, looking ? request_.head_pan : 0.0, looking ? request_.head_tilt : 0.0);
  command_.head_pan = head_.pan();
  command_.head_tilt = head_.tilt();
  return command_;
}

MotionInfo Locomotion::info() const {
  MotionInfo m;
  const GaitPattern& p = gait_.pattern();
  m.activity = activity_;
  m.gait = p.kind();
  m.phase = gait_.phase();
  m.cycle_period = p.period();
  m.speed = p.twist().v;
  m.yaw_rate = p.twist().omega;
  m.turn_radius = p.kind() == GaitKind::kTurnLeft    ? p.spec().turn_radius
                  : p.kind() == GaitKind::kTurnRight ? -p.spec().turn_radius
                                                     : 0.0;
  m.rotation_pivot = p.spec().pivot;
  m.sway_amplitude = std::abs(gait_.sway_amplitude());
  m.transition_pending = gait_.pending();
  m.pending_gait = gait_.requested().kind;
  m.pending_wait = gait_.pending_wait();
  m.last_switch_delay = gait_.last_switch_delay();
  m.last_transition_delay = gait_.last_transition_delay();
  m.transitions = gait_.transitions();
  // odometry: what was banked at falls plus what the generator holds (read without taking)
  const Eigen::Isometry2d d = odometry_ * gait_.odometry();
  m.odometry_dx = d.translation().x();
  m.odometry_dy = d.translation().y();
  m.odometry_dtheta = std::atan2(d.linear()(1, 0), d.linear()(0, 0));
  m.head_pan = command_.head_pan;
  m.head_tilt = command_.head_tilt;
  m.fallen_side = fall_.side();
  m.falls = falls_;
  m.stand_up_attempts = stand_up_attempts_;
  m.kicks = kicks_;
  m.kick_pending = kick_wanted_;
  m.kicks_requested = kicks_requested_;
  m.kicks_dropped = kicks_dropped_;
  m.last_kick_drop = last_kick_drop_;
  m.unreachable_targets = unreachable_;
  m.rejected_inputs = rejected_;
  return m;
}

MotionInfo Locomotion::take_motion_info() {
  const MotionInfo m = info();
  gait_.take_odometry();
  odometry_.setIdentity();
  return m;
}

}  // namespace qs::locomotion
