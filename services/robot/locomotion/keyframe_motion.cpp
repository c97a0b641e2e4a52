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
  require(raise >= 0.0 && raise <= 0.03, o, "raise", raise, "must lie in [0, 0.03] m");
  require(lift > 0.0 && lift <= 0.06, o, "lift", lift, "must lie in (0, 0.06] m");
  require(draw_back > 0.0 && draw_back <= 0.06, o, "draw_back", draw_back,
          "must lie in (0, 0.06] m");
  require(follow_through > 0.0 && follow_through <= 0.06, o, "follow_through", follow_through,
          "must lie in (0, 0.06] m");
  require(reach > 0.0 && reach <= 0.1, o, "reach", reach, "must lie in (0, 0.1] m");
  require(contact_x >= 0.0 && contact_x <= reach, o, "contact_x", contact_x,
          "must lie in [0, reach]");
  require(contact_gap > 0.0 && contact_gap <= 0.1, o, "contact_gap", contact_gap,
          "must lie in (0, 0.1] m");
  require(strike_height >= 0.0 && strike_height <= lift, o, "strike_height", strike_height,
          "must lie in [0, lift]");
  require(max_rise >= 0.0 && max_rise <= 1.0, o, "max_rise", max_rise, "must lie in [0, 1]");
  require(max_aim_offset >= 0.0 && max_aim_offset <= 0.04, o, "max_aim_offset", max_aim_offset,
          "must lie in [0, 0.04] m");
  require(max_angle >= 0.0 && max_angle <= 0.8, o, "max_angle", max_angle,
          "must lie in [0, 0.8] rad");
  require(strike_speed_fraction > 0.0 && strike_speed_fraction <= 1.0, o, "strike_speed_fraction",
          strike_speed_fraction, "must lie in (0, 1]");
  for (double t : {shift_time, lift_time, retract_time, lower_time, unshift_time})
    require(t > 0.0, o, "*_time", t, "must be positive");
}

WhipRates whip_rates(const model::RobotModel& model, int leg, const Eigen::Vector3d& q, double vmax,
                     double max_rise) {
  // the paw's Jacobian by central differences (columns: rotator, elevator, knee)
  Eigen::Matrix3d jac;
  constexpr double kH = 1e-6;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d a = q, b = q;
    a[j] += kH;
    b[j] -= kH;
    jac.col(j) = (model.paw_position(leg, a) - model.paw_position(leg, b)) / (2 * kH);
  }
  // search the rotator and knee rates; the elevator cancels the sideways speed they cause
  WhipRates best;
  constexpr int kSteps = 60;
  for (int i = 0; i <= kSteps; ++i)
    for (int k = 0; k <= kSteps; ++k) {
      Eigen::Vector3d w(vmax * (2.0 * i / kSteps - 1), 0.0, vmax * (2.0 * k / kSteps - 1));
      if (std::abs(jac(1, 1)) > 1e-9)
        w[1] = std::clamp(-(jac(1, 0) * w[0] + jac(1, 2) * w[2]) / jac(1, 1), -vmax, vmax);
      const Eigen::Vector3d v = jac * w;
      if (v.x() <= best.forward || v.z() < 0.0 || v.z() > max_rise * v.x() ||
          std::abs(v.y()) > 0.05 * v.x())
        continue;
      best = {w, v.x(), v.z()};
    }
  return best;
}

namespace {

// Joint angles clamped to the leg's limits.
Eigen::Vector3d clamp_to_limits(const model::RobotModel& m, Eigen::Vector3d q) {
  for (int j = 0; j < 3; ++j) q[j] = std::clamp(q[j], m.leg_limits[j].lower, m.leg_limits[j].upper);
  return q;
}

struct WhipPath {
  Eigen::Vector3d start, end, lead;  // rad: run-up start, follow-through end, servo lead
  double duration = 0.0;             // s, start to end at the whip's rates
};

// The whip through contact pose qc: back along its rates for the run-up (shortened while the
// paw would come nearer the carpet than half the strike height), on for the follow-through.
WhipPath whip_path(const LegKinematics& kin, int leg, const Eigen::Vector3d& qc, double z_floor,
                   const KickParameters& p, double vmax) {
  const model::RobotModel& m = kin.model();
  const WhipRates w = whip_rates(m, leg, qc, vmax, p.max_rise);
  WhipPath path;
  if (w.forward <= 0.0) {  // no forward whip here: a plain push from the contact pose
    path.start = path.end = qc;
    path.duration = 0.05;
    return path;
  }
  double pre = p.draw_back / w.forward;
  while (pre > 0.01 && m.paw_position(leg, clamp_to_limits(m, qc - w.rate * pre)).z() < z_floor)
    pre *= 0.8;
  const double post = p.follow_through / w.forward;
  path.start = clamp_to_limits(m, qc - w.rate * pre);
  path.end = clamp_to_limits(m, qc + w.rate * post);
  // a P servo moving at rate w lags its target by w / gain: lead it by as much
  path.lead = w.rate / m.servo.gain;
  path.duration = pre + post;
  return path;
}

}  // namespace

KeyframeMotion make_kick(const LegKinematics& kin, const GaitGeometry& g, int leg,
                         const KickParameters& p, double ball_dy, double ball_dx, double angle) {
  QS_CHECK(leg == model::kFrontLeft || leg == model::kFrontRight);
  p.validate();
  // the body moves over the three support paws: in the trunk frame the paws move back
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int l = 0; l < model::kLegs; ++l)
    if (l != leg) centroid += g.neutral[l] / 3.0;
  const Eigen::Vector2d shift = p.shift_fraction * (centroid - g.com);

  // the support legs stretch by `raise` while the body is shifted (higher hips: a faster whip)
  const auto raise = [&](const Eigen::Vector2d& body_shift) {
    return body_shift.squaredNorm() > 0.0 ? p.raise : 0.0;
  };
  const auto pose = [&](const Eigen::Vector2d& body_shift, const Eigen::Vector3d& kick_paw) {
    LegJoints q{};
    for (int l = 0; l < model::kLegs; ++l) {
      const Eigen::Vector2d xy = g.neutral[l] - body_shift;
      const Eigen::Vector3d paw =
          l == leg ? kick_paw : Eigen::Vector3d(xy.x(), xy.y(), g.ground_z - raise(body_shift));
      const LegSolution s = kin.solve(l, paw);
      for (int j = 0; j < model::kJointsPerLeg; ++j) q[3 * l + j] = s.q[j];
    }
    return q;
  };
  const auto with_leg = [&](LegJoints q, const Eigen::Vector3d& leg_q) {
    for (int j = 0; j < model::kJointsPerLeg; ++j) q[3 * leg + j] = leg_q[j];
    return q;
  };
  const Eigen::Vector2d home = g.neutral[leg] - shift;
  // the ball's line and the contact, ahead of the stand foothold; the body has shifted by
  // `shift` since, so in the trunk frame they (like the paws) moved by -shift
  // an angled kick: the paw's centre at the contact lies contact_gap behind the ball's
  // centre along the direction the ball is to leave in
  const double theta = std::isfinite(angle) && std::isfinite(ball_dy)
                           ? std::clamp(angle, -p.max_angle, p.max_angle)
                           : 0.0;
  const double y =
      g.neutral[leg].y() - shift.y() +
      std::clamp(std::isfinite(ball_dy) ? ball_dy - p.contact_gap * std::sin(theta) : 0.0,
                 -p.max_aim_offset, p.max_aim_offset);
  double ahead =
      std::clamp(std::isfinite(ball_dx) ? ball_dx - p.contact_gap * std::cos(theta) : p.contact_x,
                 0.0, p.reach);
  const double z0 = g.ground_z - p.raise;  // the carpet, in the trunk frame while shifted
  const double zs = z0 + p.strike_height;
  // a contact out of reach moves back until the paw reaches it: the whip then meets the
  // ball in its follow-through, or not at all
  const auto contact_at = [&](double a) {
    return Eigen::Vector3d(g.neutral[leg].x() - shift.x() + a, y, zs);
  };
  while (ahead > 0.0 && !kin.solve(leg, contact_at(ahead)).reachable) ahead -= 0.005;
  const LegJoints contact = pose(shift, contact_at(std::max(ahead, 0.0)));
  const Eigen::Vector3d qc(contact[3 * leg], contact[3 * leg + 1], contact[3 * leg + 2]);
  double vmax = kin.model().leg_limits[0].max_speed;
  for (const model::JointLimits& l : kin.model().leg_limits) vmax = std::min(vmax, l.max_speed);
  vmax *= p.strike_speed_fraction;
  const WhipPath whip = whip_path(kin, leg, qc, z0 + 0.5 * p.strike_height, p, vmax);

  std::vector<Keyframe> f;
  f.push_back({"shift", p.shift_time, pose(shift, {home.x(), home.y(), z0})});
  f.push_back({"lift", p.lift_time, pose(shift, {home.x(), y, z0 + p.lift})});
  f.push_back({"draw-back", p.lift_time, with_leg(contact, whip.start)});
  // the whip: the target leads the joints by their servo lag, so that they run at the
  // whip's rates from the first tick and pass the contact pose at full speed
  f.push_back({"whip-start", 0.01, with_leg(contact, whip.start + whip.lead), true});
  f.push_back({"whip", whip.duration, with_leg(contact, whip.end + whip.lead), true});
  f.push_back({"retract", p.retract_time, pose(shift, {home.x(), home.y(), z0 + p.lift})});
  f.push_back({"lower", p.lower_time, pose(shift, {home.x(), home.y(), z0})});
  const Eigen::Vector2d none = Eigen::Vector2d::Zero();
  const LegJoints stand = pose(none, {g.neutral[leg].x(), g.neutral[leg].y(), g.ground_z});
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
