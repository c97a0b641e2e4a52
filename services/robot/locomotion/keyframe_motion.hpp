// Scripted whole-leg motions as keyframe sequences in joint space: the kick and the
// stand-up from lying on a side.
//
// Reads: the joint targets at the start (start()), dt per tick.
// Provides: joint targets (rad, index 3 * leg + joint) moving from frame to frame with a
// smoothstep profile (zero joint speed at every keyframe; peak speed 1.5 x the mean), or
// at constant speed for a frame marked linear (the kick's strike).
//
// The stand-up (to be validated in ODE, so every angle and time is a parameter): the legs
// on the ground side lie in the ground plane and their pitch joints sweep them along it.
//  1 lift:    the ground-side legs roll inward, off the ground; the upper legs spread.
//  2 sweep:   ground-side front leg forward and up past the head, hind leg backward and up,
//             knees folded on, so both paws end beyond the top face of the trunk.
//  3 push:    the ground-side legs roll outward, pressing those paws into the ground: the
//             reaction lifts the trunk's top side and rolls the body over the edge at its
//             ground-side hips onto its belly; the upper legs stand ready to catch it.
//  4 hold:    the roll completes.
//  5 recover: the ground-side legs swing back down under the body.
//  6 settle:  all legs into the stand pose.
// Lying on the right is the mirror image (leg roles swapped; the joint convention makes the
// angles identical).
// Lying on the back, frames 1-4 with the left legs lever the left side up (their paws,
// swept past the trunk's ends, now press on the ground beside the top face), and the body
// rolls onto its right side, from where the right-side stand-up follows.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "services/robot/locomotion/gait_pattern.hpp"
#include "services/robot/locomotion/leg_kinematics.hpp"

namespace qs::locomotion {

struct Keyframe {
  std::string name;
  double duration = 0.0;  // s, time to reach this frame from the previous one
  LegJoints q{};          // rad
  // false: smoothstep from the previous frame (zero speed at both ends, peak 1.5 x the
  // mean); true: constant joint speed (the kick's strike meets the ball at full speed)
  bool linear = false;
};

class KeyframeMotion {
 public:
  KeyframeMotion() = default;
  KeyframeMotion(std::string name, std::vector<Keyframe> frames);

  void start(const LegJoints& from);
  const LegJoints& step(double dt);  // the targets after dt more seconds
  bool done() const { return elapsed_ >= duration_; }
  double elapsed() const { return elapsed_; }
  double duration() const { return duration_; }
  const std::string& name() const { return name_; }
  const std::vector<Keyframe>& frames() const { return frames_; }
  // Targets t seconds after start (start() sets the frame before the first).
  LegJoints at(double t) const;
  // Largest joint speed of the profile, rad/s.
  double peak_speed() const;

 private:
  std::string name_;
  std::vector<Keyframe> frames_;
  LegJoints from_{};
  LegJoints now_{};
  double elapsed_ = 0.0;
  double duration_ = 0.0;
};

struct StandUpParameters {
  double lift_elevator = -0.35;  // rad, ground-side legs rolled inward (off the ground)
  double upper_elevator = 0.3;   // rad, upper legs spread during the sweep
  double sweep_rotator = 2.0;    // rad, ground-side front leg +, hind leg - (toward the top face)
  double sweep_knee = 1.0;       // rad, ground-side knees folded on: front +, hind -
  double push_elevator = 1.3;    // rad, ground-side legs rolled outward into the ground
  double tip_rotator = 2.0;      // rad, on an end: the ground-end legs swung toward that end
  double tip_elevator = 0.8;     // rad, ... and the left one rolled outward, to topple sideways
  double tip_time = 0.5;         // s
  double lift_time = 0.3;        // s
  double sweep_time = 0.8;       // s
  double push_time = 0.7;        // s
  double hold_time = 0.4;        // s
  double recover_time = 0.8;     // s
  double settle_time = 0.5;      // s
  void validate(const model::RobotModel& model) const;
};

// The stand-up for a robot lying on `side` (kLeft or kRight), ending in `stand`.
KeyframeMotion make_stand_up(FallSide side, const LegJoints& stand,
                             const StandUpParameters& params);

// From standing on one end of the trunk (kFront: nose down, kRear: nose up) onto the belly,
// the back or a side: the legs at the ground end swing hard toward that end, so their paws
// push the end up and the robot topples; it ends lying, legs pushed, not in the stand.
KeyframeMotion make_tip_over(FallSide side, const LegJoints& stand,
                             const StandUpParameters& params);

// From lying on the back onto the right side: the left-side stand-up's lift, sweep, push and
// hold. It ends lying on the side, legs swept, not in the stand.
KeyframeMotion make_roll_over(const LegJoints& stand, const StandUpParameters& params);

struct KickParameters {
  double shift_fraction = 0.2;    // body moved this fraction from G toward the support centroid
  double raise = 0.02;            // m, support legs stretched: the hips this much higher
  double lift = 0.04;             // m, kicking paw raised above the ground
  double draw_back = 0.035;       // m, the whip's run-up: paw travel before the contact
  double follow_through = 0.03;   // m, the whip's paw travel after the contact
  double reach = 0.085;           // m, the contact lies at most this far ahead of the foothold
  double contact_x = 0.045;       // m, contact ahead of the foothold when the ball's x is unknown
  double contact_gap = 0.05;      // m, paw centre behind the ball's centre at the contact
                                  // (ball radius + paw radius)
  double strike_height = 0.015;   // m, paw centre above its ground height at the contact:
                                  // 1.5 cm below the ball's centre (0.03 m above a paw's), so
                                  // the rising paw lifts the ball a little into a roll
  double max_rise = 0.6;          // the paw may rise at most this fraction of its forward
                                  // speed at the contact (top spin), never sink
  double max_aim_offset = 0.025;  // m, the strike moves sideways to the ball by at most this
  double max_angle = 0.5;         // rad, an angled kick leaves at most this far off the axis
  double strike_speed_fraction = 1;  // of the servos' max_speed, the fastest joint's speed
  double shift_time = 0.3;           // s
  double lift_time = 0.25;           // s, lift and draw back
  double retract_time = 0.3;         // s
  double lower_time = 0.2;           // s
  double unshift_time = 0.3;         // s
  void validate() const;
};

// The joint rates of a whip at pose q of `leg`: rotator and knee (and the elevator holding
// the paw's line) at most `vmax`, giving the paw the most forward (+x) speed with a rise of
// at most max_rise of it. `forward` and `rise` are the paw's speeds (m/s, trunk frame).
struct WhipRates {
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();  // rad/s, rotator, elevator, knee
  double forward = 0.0;
  double rise = 0.0;
};
WhipRates whip_rates(const model::RobotModel& model, int leg, const Eigen::Vector3d& q, double vmax,
                     double max_rise);

// A kick with front leg `leg` (0 FL or 3 FR) from the stand footholds of `geometry`;
// the body first shifts over the other three paws. The paw meets the ball in a whip: on a
// straight line in joint space through the contact pose (paw centre contact_gap behind the
// ball's centre, at its height, on its line), at the whip_rates of that pose, so that the
// fastest joint runs at strike_speed_fraction of the servo limit at the contact. `ball_dx`,
// `ball_dy`: the ball's centre ahead of / across from the kicking paw's stand foothold (m,
// trunk frame); NaN: unknown (contact_x ahead, on the paw's own line). Offsets are clamped
// (reach, max_aim_offset), and so are unreachable paw targets.
// `angle`: the ball's direction off the body axis (rad, + left, clamped to max_angle): the
// paw meets the ball contact_gap behind its centre along that direction, so that the line of
// centres, along which the ball leaves, points there (a known ball only).
KeyframeMotion make_kick(const LegKinematics& kinematics, const GaitGeometry& geometry, int leg,
                         const KickParameters& params, double ball_dy = 0.0,
                         double ball_dx = std::numeric_limits<double>::quiet_NaN(),
                         double angle = 0.0);

// A plain move to `target` in `duration` seconds (e.g. back to the stand).
KeyframeMotion make_move(const std::string& name, const LegJoints& target, double duration);

}  // namespace qs::locomotion
