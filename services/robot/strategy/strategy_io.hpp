// What the strategy reads and what it writes, as plain structs. The strategy knows
// nothing of vision, locomotion or DDS: a thin adapter in the robot program fills
// StrategyInput from the vision result (qs::msg::VisionObject) and the locomotion report
// (MotionInfo), and turns StrategyOutput into a locomotion MotionRequest.
//
// Frames: body frame = trunk frame: origin at the trunk centre, x forward, y left, z up.
// Angles: positive to the left (counter-clockwise seen from above) and up. SI units.
#pragma once

#include <limits>
#include <vector>

namespace qs::strategy {

// The paper's identified objects, in the order of qs::msg::ObjectLabel.
enum class PerceptLabel { kBall, kBeacon, kGoalYellow, kGoalBlue, kPlayerRed, kPlayerBlue, kEdge };

// One identified object of one camera frame: a mirror of qs::msg::VisionObject.
struct Percept {
  PerceptLabel label = PerceptLabel::kBall;
  int beacon_id = 0;       // 1..6 for a beacon (numbered as in the field file), 0 otherwise
  double azimuth = 0;      // rad, from the camera axis, positive to the left
  double elevation = 0;    // rad, from the camera axis, positive up
  double distance = -1;    // m, rough, from the camera; < 0 when not estimated (players)
  double area = 0;         // px, of the image object
  int bbox_x0 = 0;         // px, bounding box, inclusive
  int bbox_y0 = 0;         // px
  int bbox_x1 = 0;         // px
  int bbox_y1 = 0;         // px
  bool too_close = false;  // players only: the paper's collision alert
};

// The result of one camera frame: everything the camera saw then, nothing more.
struct PerceptFrame {
  double capture_time = 0;       // s, simulated time of the exposure
  std::vector<Percept> objects;  // empty: the frame showed nothing identifiable
};

// Nominal body motion since the previous call, expressed in the body frame of that
// previous call (what locomotion's MotionInfo.odometry_* holds).
struct Odometry {
  double dx = 0;      // m, forward
  double dy = 0;      // m, to the left
  double dtheta = 0;  // rad, counter-clockwise
};

// One call's input. Call as often as convenient (every tick, or every frame); the
// strategy decides every 200 ms of simulated time and steers on every call.
struct StrategyInput {
  double time = 0;                      // s, simulated, non-decreasing
  const PerceptFrame* frame = nullptr;  // the newest vision result if one arrived since the
                                        // last call, nullptr otherwise
  Odometry odometry;                    // body motion since the last call
  double head_pan = 0;                  // rad, measured pan of the head, positive left
  bool touched = false;                 // this robot touched the ball since the last call
  bool scored = false;                  // this robot scored since the last call
  // rad, measured tilt of the head, positive up; NaN if unknown (then a ball that should be
  // in view but is not seen does not count as missing)
  double head_tilt = std::numeric_limits<double>::quiet_NaN();
  // the legs stand still (MotionInfo: the stand, no transition pending, no kick): a kick is
  // asked for only then, so that the paw meets the ball where it was seen (a robot still
  // walking is stopped first)
  bool standing = true;
  bool kick_busy = false;  // a kick is pending or playing (MotionInfo): no new kick is asked
};

// What the strategy asks of locomotion (maps onto MotionRequest).
struct MotionIntent {
  enum class Kind {
    kStop,    // stand still
    kWalk,    // straight; speed signed, > 0 forward
    kTurn,    // forward on a circle; turn_radius signed, > 0 with the centre on the left
    kRotate,  // about the centre of gravity, or rotation_pivot ahead of it (an orbit)
  };
  enum class Rotation { kCcw, kCw };  // kCcw turns to the left

  Kind kind = Kind::kStop;
  double speed = 0;                    // m/s: kWalk signed, kTurn > 0 along the arc
  double turn_radius = 0;              // m: kTurn only, signed, |r| >= the gait's minimum radius
  Rotation rotation = Rotation::kCcw;  // kRotate only
  double rotation_rate = 0;            // rad/s, > 0: kRotate only
  double rotation_pivot = 0;           // m, >= 0, kRotate only: the centre this far ahead
  // kStop only: a stop for a kick. A creeping robot then stands at once on the footholds
  // where its paws are (GaitParameters::quick_stand_within) instead of stepping in place
  bool for_kick = false;
};

// Where the head should look: a body-frame direction (maps onto MotionRequest.head_*).
struct HeadRequest {
  double pan = 0;   // rad, target azimuth, positive left
  double tilt = 0;  // rad, target tilt, positive up
};

struct StrategyOutput {
  MotionIntent motion;
  HeadRequest head;
  bool kick = false;       // kick once now (asked only while the legs stand; motion is kStop)
  bool kick_left = false;  // with the front-left leg (the ball lies left of the body axis)
  // m, body frame: the ball's y when the kick was asked for (the paw strikes on that line)
  double kick_ball_y = std::numeric_limits<double>::quiet_NaN();
  double kick_ball_x = std::numeric_limits<double>::quiet_NaN();  // m, body frame, ahead
  // rad, + left: the direction off the body axis the ball is to leave in (an angled kick:
  // the paw meets it off centre; within the kick's max_angle and the paw's reach)
  double kick_angle = 0.0;
};

}  // namespace qs::strategy
