#include "services/robot/locomotion/keyframe_motion.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/config/yaml_config.hpp"
#include "common/util/check.hpp"

namespace qs::locomotion {
namespace {

double smoothstep(double s) { return s * s * (3.0 - 2.0 * s); }

void require(bool ok, const char* owner, const char* field, double value, const char* rule) {
  if (ok && std::isfinite(value)) return;
  std::ostringstream m;
  m << owner << "." << field << " = " << value << ": " << rule;
  throw config::ConfigError(m.str());
}

void set_leg(LegJoints& q, int leg, double q0, double q1, double q2) {
  q[3 * leg] = q0;
  q[3 * leg + 1] = q1;
  q[3 * leg + 2] = q2;
}

}  // namespace

KeyframeMotion::KeyframeMotion(std::string name, std::vector<Keyframe> frames)
    : name_(std::move(name)), frames_(std::move(frames)) {
  for (const Keyframe& f : frames_) {
    QS_CHECK(f.duration > 0.0);
    duration_ += f.duration;
  }
  elapsed_ = duration_;  // done until started
}

void KeyframeMotion::start(const LegJoints& from) {
  from_ = from;
  now_ = from;
  elapsed_ = 0.0;
}

const LegJoints& KeyframeMotion::step(double dt) {
  elapsed_ = std::min(duration_, elapsed_ + dt);
  now_ = at(elapsed_);
  return now_;
}

LegJoints KeyframeMotion::at(double t) const {
  LegJoints prev = from_;
  for (const Keyframe& f : frames_) {
    if (t < f.duration) {
      const double s = std::clamp(t / f.duration, 0.0, 1.0);
      const double w = f.linear ? s : smoothstep(s);
      LegJoints q;
      for (size_t j = 0; j < q.size(); ++j) q[j] = prev[j] + w * (f.q[j] - prev[j]);
      return q;
    }
    t -= f.duration;
    prev = f.q;
  }
  return prev;
}

double KeyframeMotion::peak_speed() const {
  double peak = 0.0;
  LegJoints prev = from_;
  for (const Keyframe& f : frames_) {
    for (size_t j = 0; j < prev.size(); ++j)
      peak = std::max(peak, (f.linear ? 1.0 : 1.5) * std::abs(f.q[j] - prev[j]) / f.duration);
    prev = f.q;
  }
  return peak;
}

void StandUpParameters::validate(const model::RobotModel& m) const {
  const char* o = "StandUpParameters";
  const auto within = [&](const char* field, double v, int joint) {
    require(v >= m.leg_limits[joint].lower && v <= m.leg_limits[joint].upper, o, field, v,
            "must lie within the joint's limits");
  };
  within("lift_elevator", lift_elevator, 1);
  within("upper_elevator", upper_elevator, 1);
  within("sweep_rotator", sweep_rotator, 0);
  within("sweep_rotator", -sweep_rotator, 0);
  within("sweep_knee", sweep_knee, 2);
  within("sweep_knee", -sweep_knee, 2);
  within("push_elevator", push_elevator, 1);
  within("tip_rotator", tip_rotator, 0);
  within("tip_rotator", -tip_rotator, 0);
  within("tip_elevator", tip_elevator, 1);
  for (double t :
       {lift_time, sweep_time, push_time, hold_time, recover_time, settle_time, tip_time})
    require(t > 0.0, o, "*_time", t, "must be positive");
}

KeyframeMotion make_stand_up(FallSide side, const LegJoints& stand, const StandUpParameters& p) {
  QS_CHECK(side == FallSide::kLeft || side == FallSide::kRight);
  const bool left = side == FallSide::kLeft;
  const int ground_front = left ? model::kFrontLeft : model::kFrontRight;
  const int ground_hind = left ? model::kHindLeft : model::kHindRight;
  const int upper_front = left ? model::kFrontRight : model::kFrontLeft;
  const int upper_hind = left ? model::kHindRight : model::kHindLeft;
  const auto stand_of = [&](int leg, int j) { return stand[3 * leg + j]; };
  const auto upper = [&](LegJoints& q, double roll) {
    for (int leg : {upper_front, upper_hind})
      set_leg(q, leg, stand_of(leg, 0), roll, stand_of(leg, 2));
  };

  std::vector<Keyframe> f;
  LegJoints q = stand;
  // 1 ground-side legs off the ground, upper legs spread
  set_leg(q, ground_front, stand_of(ground_front, 0), p.lift_elevator, stand_of(ground_front, 2));
  set_leg(q, ground_hind, stand_of(ground_hind, 0), p.lift_elevator, stand_of(ground_hind, 2));
  upper(q, p.upper_elevator);
  f.push_back({"lift", p.lift_time, q});
  // 2 sweep the ground-side paws past the ends of the trunk to beyond its top face
  set_leg(q, ground_front, p.sweep_rotator, p.lift_elevator, p.sweep_knee);
  set_leg(q, ground_hind, -p.sweep_rotator, p.lift_elevator, -p.sweep_knee);
  f.push_back({"sweep", p.sweep_time, q});
  // 3 press them into the ground: the top side rises, the body rolls onto its belly
  set_leg(q, ground_front, p.sweep_rotator, p.push_elevator, p.sweep_knee);
  set_leg(q, ground_hind, -p.sweep_rotator, p.push_elevator, -p.sweep_knee);
  upper(q, 0.0);
  f.push_back({"push", p.push_time, q});
  f.push_back({"hold", p.hold_time, q});
  // 5 the ground-side legs swing back down under the body
  set_leg(q, ground_front, stand_of(ground_front, 0), 0.5 * p.push_elevator,
          stand_of(ground_front, 2));
  set_leg(q, ground_hind, stand_of(ground_hind, 0), 0.5 * p.push_elevator,
          stand_of(ground_hind, 2));
  f.push_back({"recover", p.recover_time, q});
  f.push_back({"settle", p.settle_time, stand});
  return KeyframeMotion(left ? "stand-up-left" : "stand-up-right", std::move(f));
}

KeyframeMotion make_tip_over(FallSide side, const LegJoints& stand, const StandUpParameters& p) {
  QS_CHECK(side == FallSide::kFront || side == FallSide::kRear);
  // nose down: the front legs touch the ground and swing forward (+); nose up: the hind
  // legs, backward (-). The left one also rolls outward, so the end tips over sideways
  // rather than balancing on the trunk's end face.
  const bool front = side == FallSide::kFront;
  const double sweep = front ? p.tip_rotator : -p.tip_rotator;
  const int left = front ? model::kFrontLeft : model::kHindLeft;
  const int right = front ? model::kFrontRight : model::kHindRight;
  std::vector<Keyframe> f;
  LegJoints q = stand;
  set_leg(q, left, sweep, p.tip_elevator, 0.0);
  set_leg(q, right, sweep, 0.0, 0.0);
  f.push_back({"tip", p.tip_time, q});
  f.push_back({"hold", p.hold_time, q});
  return KeyframeMotion("tip-over", std::move(f));
}

KeyframeMotion make_roll_over(const LegJoints& stand, const StandUpParameters& p) {
  std::vector<Keyframe> f = make_stand_up(FallSide::kLeft, stand, p).frames();
  f.resize(4);  // lift, sweep, push, hold
  return KeyframeMotion("roll-over", std::move(f));
}

void KickParameters::validate() const {
  const char* o = "KickParameters";
  require(shift_fraction >= 0.0 && shift_fraction <= 1.0, o, "shift_fraction", shift_fraction,
          "must lie in [0, 1]");
  require(lift > 0.0 && lift <= 0.06, o, "lift", lift, "must lie in (0, 0.06] m");
  require(draw_back >= 0.0 && draw_back <= 0.06, o, "draw_back", draw_back,
          "must lie in [0, 0.06] m");
  require(reach > 0.0 && reach <= 0.1, o, "reach", reach, "must lie in (0, 0.1] m");
  require(strike_height >= 0.0 && strike_height <= lift, o, "strike_height", strike_height,
          "must lie in [0, lift]");
  require(max_aim_offset >= 0.0 && max_aim_offset <= 0.04, o, "max_aim_offset", max_aim_offset,
          "must lie in [0, 0.04] m");
  require(strike_speed_fraction > 0.0 && strike_speed_fraction <= 1.0, o, "strike_speed_fraction",
          strike_speed_fraction, "must lie in (0, 1]");
  for (double t : {shift_time, lift_time, strike_time, retract_time, lower_time, unshift_time})
    require(t > 0.0, o, "*_time", t, "must be positive");
}

KeyframeMotion make_kick(const LegKinematics& kin, const GaitGeometry& g, int leg,
                         const KickParameters& p, double ball_dy) {
  QS_CHECK(leg == model::kFrontLeft || leg == model::kFrontRight);
  p.validate();
  // the body moves over the three support paws: in the trunk frame the paws move back
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int l = 0; l < model::kLegs; ++l)
    if (l != leg) centroid += g.neutral[l] / 3.0;
  const Eigen::Vector2d shift = p.shift_fraction * (centroid - g.com);

  const auto pose = [&](const Eigen::Vector2d& body_shift, const Eigen::Vector3d& kick_paw) {
    LegJoints q{};
    for (int l = 0; l < model::kLegs; ++l) {
      const Eigen::Vector2d xy = g.neutral[l] - body_shift;
      const Eigen::Vector3d paw = l == leg ? kick_paw : Eigen::Vector3d(xy.x(), xy.y(), g.ground_z);
      const LegSolution s = kin.solve(l, paw);
      for (int j = 0; j < model::kJointsPerLeg; ++j) q[3 * l + j] = s.q[j];
    }
    return q;
  };
  const Eigen::Vector2d home = g.neutral[leg] - shift;
  // the strike runs on the ball's line ahead of the stand foothold; the body has shifted
  // by `shift` since, so in the trunk frame that line (like the paws) moved by -shift
  const double y =
      g.neutral[leg].y() - shift.y() +
      std::clamp(std::isfinite(ball_dy) ? ball_dy : 0.0, -p.max_aim_offset, p.max_aim_offset);
  const double x0 = g.neutral[leg].x() - shift.x();
  const double z0 = g.ground_z;
  const double zs = z0 + p.strike_height;
  std::vector<Keyframe> f;
  f.push_back({"shift", p.shift_time, pose(shift, {home.x(), home.y(), z0})});
  f.push_back({"lift", p.lift_time, pose(shift, {x0 - p.draw_back, y, zs})});
  // the strike: straight ahead at the ball's height, in pieces at constant joint speed
  // (the joint that moves most runs at the speed limit), so the paw keeps its line
  double vmax = kin.model().leg_limits[0].max_speed;
  for (const model::JointLimits& l : kin.model().leg_limits) vmax = std::min(vmax, l.max_speed);
  vmax *= p.strike_speed_fraction;
  constexpr int kPieces = 4;
  const double min_piece = p.strike_time / kPieces;
  for (int i = 1; i <= kPieces; ++i) {
    const double x = x0 - p.draw_back + (p.reach + p.draw_back) * i / kPieces;
    const LegJoints q = pose(shift, {x, y, zs});
    double widest = 0.0;
    for (size_t j = 0; j < q.size(); ++j) widest = std::max(widest, std::abs(q[j] - f.back().q[j]));
    f.push_back({"strike", std::max(min_piece, widest / vmax), q, true});
  }
  f.push_back({"retract", p.retract_time, pose(shift, {home.x(), home.y(), z0 + p.lift})});
  f.push_back({"lower", p.lower_time, pose(shift, {home.x(), home.y(), z0})});
  const Eigen::Vector2d none = Eigen::Vector2d::Zero();
  const LegJoints stand = pose(none, {g.neutral[leg].x(), g.neutral[leg].y(), z0});
  f.push_back({"unshift", p.unshift_time, stand});
  // no smoothstep frame asks more than the servo's speed (its peak is 1.5 x the mean)
  LegJoints prev = stand;
  for (Keyframe& k : f) {
    double widest = 0.0;
    for (size_t j = 0; j < prev.size(); ++j) widest = std::max(widest, std::abs(k.q[j] - prev[j]));
    if (!k.linear) k.duration = std::max(k.duration, 1.5 * widest / vmax);
    prev = k.q;
  }
  return KeyframeMotion(leg == model::kFrontLeft ? "kick-left" : "kick-right", std::move(f));
}

KeyframeMotion make_move(const std::string& name, const LegJoints& target, double duration) {
  return KeyframeMotion(name, {{name, duration, target}});
}

}  // namespace qs::locomotion
