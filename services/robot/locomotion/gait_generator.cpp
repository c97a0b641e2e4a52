#include "services/robot/locomotion/gait_generator.hpp"

#include <algorithm>
#include <cmath>

#include "common/util/check.hpp"

namespace qs::locomotion {
namespace {

constexpr unsigned kClass1 = 0b0101;  // quarters 0 and 2
constexpr unsigned kQuarter1 = 0b0010;
constexpr unsigned kQuarter3 = 0b1000;
constexpr unsigned kQuarters13 = 0b1010;
constexpr unsigned kAnyQuarter = 0b1111;

bool straight(GaitKind k) { return k == GaitKind::kForward || k == GaitKind::kBackward; }
bool turn(GaitKind k) { return k == GaitKind::kTurnLeft || k == GaitKind::kTurnRight; }
bool rotation(GaitKind k) { return k == GaitKind::kRotateCcw || k == GaitKind::kRotateCw; }
unsigned turn_quarter(GaitKind k) { return k == GaitKind::kTurnRight ? kQuarter1 : kQuarter3; }

double wrap01(double phase) {
  const double p = phase - std::floor(phase);
  return p >= 1.0 ? 0.0 : p;
}

GaitSpec still(const GaitSpec& s) { return {s.kind, 0.0, s.turn_radius, 0.0}; }

}  // namespace

GaitGenerator::GaitGenerator(const GaitGeometry& geometry, const GaitParameters& params,
                             const LegKinematics* kinematics)
    : geometry_(geometry),
      params_(params),
      kinematics_(kinematics),
      current_(geometry, params, GaitSpec{}) {
  params_.validate();
  reset_to_stand();
}

void GaitGenerator::reset_to_stand() {
  current_ = GaitPattern(geometry_, params_, GaitSpec{});
  desired_ = GaitSpec{};
  last_raw_ = GaitSpec{};
  phase_ = 0.0;
  sway_amplitude_ = 0.0;
  for (int leg = 0; leg < model::kLegs; ++leg)
    legs_[leg] = {geometry_.neutral[leg], geometry_.neutral[leg], 0.0, geometry_.ground_z, false};
  switched_since_request_ = true;
  update_paws();
}

GaitSpec GaitGenerator::normalise(const GaitSpec& spec) const {
  return normalise_spec(spec, geometry_, params_, kinematics_, &limits_);
}

void GaitGenerator::request(const GaitSpec& spec, bool quick_stand) {
  quick_stand_ = quick_stand;
  if (spec == last_raw_) return;
  last_raw_ = spec;
  const GaitSpec s = normalise(spec);
  if (s == desired_) return;
  desired_ = s;
  if (current_.spec() == s) return;  // a queued change was withdrawn
  request_time_ = time_;
  switched_since_request_ = false;

  if (current_.kind() == GaitKind::kStand) {
    // start at phase 0: a class-1 instant with no sway offset
    phase_ = 0.0;
    switch_to(s);
    sway_amplitude_ = current_.sway_amplitude();
    begin_swings(0);
    update_paws();
  } else if (rotation(current_.kind()) && rotation(s.kind) && s.kind != current_.kind()) {
    // reversing a rotation is the same motion run backwards: mirror the phase
    const double mirrored = wrap01(1.0 - phase_);
    switch_to(s);
    remap_legs(mirrored);
    phase_ = mirrored;
    sway_amplitude_ = -sway_amplitude_;  // A sin(2 pi phase) keeps its value
    update_paws();
  }
}

void GaitGenerator::step(double dt) {
  QS_CHECK(dt > 0.0 && std::isfinite(dt));
  double remaining = dt;
  const double period = current_.period();
  while (remaining > 0.0) {
    if (current_.kind() == GaitKind::kStand) {
      time_ += remaining;
      break;
    }
    const int next_quarter = std::min(4, static_cast<int>(std::floor(4.0 * phase_)) + 1);
    const double to_boundary = 0.25 * next_quarter - phase_;
    const double span = remaining / period;
    if (span + 1e-12 >= to_boundary) {
      // a rounding remainder past the boundary is absorbed so that quarters stay exact
      const double used = span - to_boundary < 1e-12 ? remaining : to_boundary * period;
      advance(used, 0.25 * next_quarter);
      remaining -= used;
      time_ += used;
      phase_ = 0.25 * (next_quarter % 4);
      on_quarter(next_quarter % 4);
    } else {
      advance(remaining, phase_ + span);
      time_ += remaining;
      phase_ += span;
      remaining = 0.0;
    }
  }
  update_paws();
}

void GaitGenerator::advance(double dt, double phase_end) {
  const int quarter = std::min(3, static_cast<int>(std::floor(4.0 * phase_)));
  for (int leg = 0; leg < model::kLegs; ++leg) {
    LegState& l = legs_[leg];
    if (l.swing) {
      // the paw flies toward the current touchdown foothold
      const double s = std::clamp(4.0 * phase_end - quarter, 0.0, 1.0);
      const double h0 = swing_horizontal(l.from_progress);
      const double f = 1.0 - h0 < 1e-9 ? 1.0 : (swing_horizontal(s) - h0) / (1.0 - h0);
      l.pos = l.from + (current_.touchdown(leg) - l.from) * f;
      l.z = geometry_.ground_z + params_.lift_height * swing_height(s);
    } else {
      l.pos = current_.stance_motion(l.pos, dt);
    }
  }
  odometry_ = odometry_ * current_.body_motion(dt);
}

void GaitGenerator::on_quarter(int quarter) {
  // the paw in the air has reached its foothold
  for (LegState& l : legs_) {
    l.swing = false;
    l.z = geometry_.ground_z;
  }
  if (!current_.spec().moving()) ++still_quarters_;

  if (!(current_.spec() == desired_)) {
    if (desired_.kind == GaitKind::kStand) {
      const unsigned allowed = rotation(current_.kind()) ? kAnyQuarter : kClass1;
      if (current_.spec().moving()) {
        if (allowed & (1u << quarter)) {
          // a creep halts with every paw near its stand foothold: stand there at once (all
          // four paws are down at this instant, and the sway's offset is zero)
          if (quick_stand_ && paws_near_stand(params_.quick_stand_within)) {
            switch_to(desired_);
            phase_ = 0.0;
            ++quick_stands_;
          } else {
            switch_to(still(current_.spec()));
          }
        }
      } else if (still_quarters_ >= 4 && (allowed & (1u << quarter))) {
        // every paw has stepped onto its stand foothold
        switch_to(desired_);
        phase_ = 0.0;
      }
    } else {
      const Route r = route(current_.spec(), desired_);
      if (r.quarters & (1u << quarter)) switch_to(r.next);
    }
  }
  // sway changes only where its offset is zero
  if (quarter == 0 || quarter == 2 || current_.kind() == GaitKind::kStand)
    sway_amplitude_ = current_.sway_amplitude();
  begin_swings(static_cast<int>(std::lround(4.0 * phase_)) % 4);
}

GaitGenerator::Route GaitGenerator::route(const GaitSpec& cur, const GaitSpec& want) const {
  const GaitKind c = cur.kind, w = want.kind;
  const GaitSpec forward_at_cur{GaitKind::kForward, cur.speed, 0.0, 0.0};
  const GaitSpec forward_at_want{GaitKind::kForward, want.speed, 0.0, 0.0};
  if (c == w) {
    if (straight(c)) return {want, kClass1};
    if (turn(c)) return {want, turn_quarter(c)};
    return {want, kAnyQuarter};
  }
  if (straight(c)) {
    if (straight(w)) return {want, kClass1};
    if (turn(w))
      return c == GaitKind::kForward ? Route{want, turn_quarter(w)}
                                     : Route{forward_at_want, kClass1};
    return {want, kQuarters13};  // rotation
  }
  if (turn(c)) {
    if (w == GaitKind::kForward || rotation(w)) return {want, turn_quarter(c)};
    return {forward_at_cur, turn_quarter(c)};  // the other turn, backward
  }
  // rotation
  if (straight(w)) return {want, kQuarters13};
  if (turn(w)) return {want, turn_quarter(w)};
  return {want, kAnyQuarter};
}

bool GaitGenerator::paws_near_stand(double within) const {
  if (!(within > 0.0)) return false;
  for (int leg = 0; leg < model::kLegs; ++leg)
    if (legs_[leg].swing || (legs_[leg].pos - geometry_.neutral[leg]).norm() > within) return false;
  return true;
}

void GaitGenerator::switch_to(const GaitSpec& next) {
  GaitSwitch rec{time_, phase_, current_.spec(), next};
  if (switches_.size() >= 64) switches_.erase(switches_.begin());
  switches_.push_back(rec);
  ++transitions_;
  if (!switched_since_request_) {
    switched_since_request_ = true;
    last_switch_delay_ = time_ - request_time_;
  }
  current_ = GaitPattern(geometry_, params_, next);
  if (next == desired_) last_transition_delay_ = time_ - request_time_;
  if (!next.moving()) still_quarters_ = 0;
}

void GaitGenerator::remap_legs(double new_phase) {
  for (int leg = 0; leg < model::kLegs; ++leg) {
    LegState& l = legs_[leg];
    const bool swing = current_.in_swing(leg, new_phase);
    if (swing) {
      // keep the paw where it is and fly on toward the new foothold from here
      l.from = l.pos;
      l.from_progress = current_.swing_progress(leg, new_phase);
      l.z = geometry_.ground_z + params_.lift_height * swing_height(l.from_progress);
    } else {
      l.z = geometry_.ground_z;
    }
    l.swing = swing;
  }
}

void GaitGenerator::begin_swings(int quarter) {
  const int leg = current_.swing_leg(quarter);
  if (leg < 0) return;
  LegState& l = legs_[leg];
  l.swing = true;
  l.from = l.pos;
  l.from_progress = 0.0;
}

double GaitGenerator::sway_offset() const {
  return sway_amplitude_ * std::sin(2.0 * M_PI * phase_);
}

void GaitGenerator::update_paws() {
  const double sway = sway_offset();
  for (int leg = 0; leg < model::kLegs; ++leg)
    paws_[leg] = {legs_[leg].pos.x(), legs_[leg].pos.y() - sway, legs_[leg].z};
}

Eigen::Isometry2d GaitGenerator::take_odometry() {
  const Eigen::Isometry2d d = odometry_;
  odometry_.setIdentity();
  return d;
}

}  // namespace qs::locomotion
