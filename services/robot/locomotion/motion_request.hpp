// What strategy asks of locomotion (MotionRequest) and what locomotion reports back
// (MotionInfo). The paper's two threads meet only through these plain structs.
//
// Frames: body frame = trunk frame (robot_model.hpp): x forward, y left, z up. SI units.
// Signs: positive yaw (dtheta, rotation rates) is counter-clockwise seen from above (to the
// left); head pan is positive to the left, head tilt positive up.
#pragma once

#include <limits>
#include <string>

namespace qs::locomotion {

// The paper's gaits and the stand.
enum class GaitKind {
  kStand,      // all four paws on the ground at the stand footholds
  kForward,    // crawl, straight ahead
  kBackward,   // crawl, straight back (the forward gait run backwards in time)
  kTurnLeft,   // crawl on a circle whose centre lies on the left of the transverse axis
  kTurnRight,  // ... on the right
  kRotateCcw,  // rotation in place about G, counter-clockwise (to the left)
  kRotateCw,   // rotation in place about G, clockwise
};
const char* to_string(GaitKind kind);

// What the legs are doing as a whole.
enum class Activity {
  kGait,     // the gait generator drives the legs (includes the stand)
  kKick,     // the kick motion is playing
  kFallen,   // a fall was detected; the legs hold while the body settles
  kStandUp,  // the stand-up motion is playing
};
const char* to_string(Activity activity);

// Which way a fallen robot lies (from the accelerometer): on its left or right side, nose
// down (front), tail down (rear), or on its back (upside down).
enum class FallSide { kNone, kLeft, kRight, kFront, kRear, kUpsideDown };
const char* to_string(FallSide side);

// Why a requested kick did not complete.
enum class KickDrop {
  kNone,
  kFallen,  // the robot fell before or during the kick
};
const char* to_string(KickDrop drop);

struct MotionRequest {
  enum class Motion {
    kStand,      // stop (at the next class-1 instant) and stand
    kWalk,       // straight: speed > 0 forward, < 0 backward, 0 steps in place
    kTurnLeft,   // forward on a circle of turn_radius with its centre on the left
    kTurnRight,  // ... centre on the right
    kRotateCcw,  // rotate to the left at rotation_rate (about G, or rotation_pivot ahead)
    kRotateCw,   // rotate to the right at rotation_rate
    kKick,       // stop, then kick once with kick_leg (again only after another request).
                 // The kick is latched: requests that follow before it starts do not cancel
                 // it; a kick request meanwhile only updates the ball's position
  };
  enum class KickLeg { kFrontLeft, kFrontRight };

  Motion motion = Motion::kStand;
  double speed = 0.0;          // m/s, speed of G: kWalk signed; turns use |speed|
  double turn_radius = 0.5;    // m, > 0, distance from G to the turning centre (turns)
  double rotation_rate = 0.5;  // rad/s, > 0, yaw rate magnitude (rotations)
  // m, >= 0, rotations: about a point this far ahead of G on the body axis, so that G walks
  // sideways round it (an orbit round a ball in front); 0 rotates in place. Within
  // GaitParameters::max_pivot, on a 1 cm grid; the farther the pivot, the lower the rate
  // the legs can give (gait_limits.hpp)
  double rotation_pivot = 0.0;
  KickLeg kick_leg = KickLeg::kFrontRight;
  // kStand: a stop for a kick; a halted creep stands at once on the footholds where its paws
  // are (GaitParameters::quick_stand_within) instead of stepping in place first. A pending
  // kick's stop always does
  bool quick_stand = false;
  // kicks: the ball's centre across the body (m, body frame, + left), as last seen; the paw
  // strikes on that line (within KickParameters::max_aim_offset of its foothold's). NaN:
  // unknown, the paw strikes on its own line
  double kick_ball_y = std::numeric_limits<double>::quiet_NaN();
  // kicks: the ball's centre ahead of the body centre (m, body frame), as last seen; the
  // whip meets it there (within KickParameters::reach). NaN: unknown
  double kick_ball_x = std::numeric_limits<double>::quiet_NaN();
  // kicks: the direction the ball should leave in, off the body axis (rad, + left, within
  // KickParameters::max_angle): the paw meets the ball off its centre line, on the line
  // from the ball's centre back along that direction
  double kick_angle = 0.0;
  // head: the body-frame direction to look at; the pan follows it at a limited rate
  double head_pan = 0.0;   // rad, target azimuth, positive left
  double head_tilt = 0.0;  // rad, target tilt, positive up
};
const char* to_string(MotionRequest::Motion motion);

struct MotionInfo {
  Activity activity = Activity::kGait;
  GaitKind gait = GaitKind::kStand;  // the gait the legs are executing now
  double phase = 0.0;                // 0..1, position in the gait cycle (0 = hind-left lift-off)
  double cycle_period = 1.0;         // s
  double speed = 0.0;                // m/s, forward speed of G in the current gait (signed)
  double yaw_rate = 0.0;             // rad/s, current gait's nominal yaw rate
  double turn_radius = 0.0;          // m, signed: > 0 centre on the left; 0 when not turning
  double rotation_pivot = 0.0;       // m, rotations: the centre's distance ahead of G (orbits)
  double sway_amplitude = 0.0;       // m, current lateral sway amplitude of the body
  // transitions: a changed request waits for the next shared-foothold instant
  bool transition_pending = false;
  GaitKind pending_gait = GaitKind::kStand;  // what the request will lead to
  double pending_wait = 0.0;                 // s, how long the pending request has waited
  double last_switch_delay = 0.0;            // s, request to the first gait switch, last transition
  double last_transition_delay = 0.0;        // s, request to reaching the requested gait
  int transitions = 0;                       // gait switches so far
  // odometry: nominal body motion since the last take_motion_info(), in the body frame
  // at that last read
  double odometry_dx = 0.0;      // m
  double odometry_dy = 0.0;      // m
  double odometry_dtheta = 0.0;  // rad
  // head
  double head_pan = 0.0;   // rad, commanded pan now (positive left)
  double head_tilt = 0.0;  // rad, commanded tilt now (positive up)
  // supervision
  FallSide fallen_side = FallSide::kNone;  // kNone while upright
  int falls = 0;                           // falls detected so far
  int stand_up_attempts = 0;
  int kicks = 0;  // kicks completed
  // kick requests: every one is played (kicks) or dropped for a reason; none is lost
  bool kick_pending = false;  // a kick was asked for and waits for the gait to stop
  int kicks_requested = 0;
  int kicks_dropped = 0;                      // a fall pre-empted a pending or playing kick
  KickDrop last_kick_drop = KickDrop::kNone;  // why the last dropped kick was dropped
  // anomalies, counted and survived
  int unreachable_targets = 0;  // paw targets outside reach or joint limits (clamped)
  int rejected_inputs = 0;      // NaN or non-positive dt / NaN accelerometer samples
};

}  // namespace qs::locomotion
