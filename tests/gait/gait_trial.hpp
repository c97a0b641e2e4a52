// One robot in the ODE world driven by the locomotion module: walking trials (speed,
// radius, rotation, falls, fall-detector errors, transition delays) and stand-up trials.
// The robot's program runs in-process in lockstep with the physics: the same modules and
// world as a match, without DDS, on a 30 m x 30 m carpet so that walls never end a run.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/model/robot_model.hpp"
#include "services/robot/locomotion/motion_request.hpp"

namespace qs::gait_trial {

struct Options {
  std::string gait = "forward";  // forward|backward|turn-left|turn-right|rotate-cw|rotate-ccw
  std::optional<double> speed, radius, rate;
  std::optional<double> pivot;  // m, orbits: the centre ahead of G (default 0.2)
  double seconds = 60;
  int runs = 1;
  uint64_t seed = 1;
  double push = 0;  // N s, sideways pushes on the trunk, about every 2.4 s
  bool no_sway = false;
  std::optional<double> cycle;                 // s, gait cycle period T (default 1 s)
  std::optional<double> joint_speed_fraction;  // of the servo speed limit a request may use
  bool transitions = false;  // toggle between stand/forward and the gait at random instants
  std::string standup;       // left | right
  std::string robot_file = "deploy/robots/quadruped.yaml";
  double physics_step = 0.005;  // s, ODE step (a divisor of the 10 ms tick), as in a match
  // kicks: "stand" (from the stand) or "creep" (asked for while creeping forward at
  // creep_speed, as a match's approach does; the request follows the ball until it plays)
  std::string kick_from = "stand";
  double creep_speed = 0.035;  // m/s
  double kick_angle = 0.0;     // rad, kicks: the ball's direction off the body axis (+ left)
  bool step_in_place =
      false;  // every stop steps in place first (GaitParameters::quick_stand_within 0)
  bool ball_under = false;  // walking gaits: a ball placed under the trunk (run_ball_under)
};

struct RunResult {
  double speed = 0;           // m/s along the path (signed along the heading for straight gaits)
  double distance = 0;        // m, along the initial heading after the warm-up (straight gaits)
  double radius = 0;          // m, fitted circle (turns)
  double rotation_rate = 0;   // rad/s, mean yaw rate (signed, ccw positive)
  double nominal_rate = 0;    // rad/s, the gait's own yaw rate at the end (after the limits)
  double centre_drift = 0;    // m, orbits: how far the point the orbit turns about moved, per rad
  int falls = 0;              // the trunk tipped over (physics truth)
  int false_detections = 0;   // the fall detector fired while the trunk was upright
  int missed_detections = 0;  // physics falls the detector never reported
  std::vector<double> switch_delays;  // s, request to gait switch
  bool stood_up = false;
  double stand_time = 0;  // s
};

constexpr double kTick = 0.01;   // s, control period as in a match
constexpr double kWarmup = 3.0;  // s, excluded from the rate measurements (start from stand)

// Throws std::invalid_argument for an unknown gait name.
locomotion::MotionRequest request_for(const Options& o);
RunResult run_walk(const Options& o, const model::RobotModel& robot, int run);
RunResult run_standup(const Options& o, const model::RobotModel& robot, int run);
// A robot walking forward is pushed over by a large sideways impulse: true if the fall
// detector reported it (and when, in s after the push).
struct PushOverResult {
  bool physics_fell = false;
  bool detected = false;
  double detection_delay = 0;
};
PushOverResult run_push_over(const model::RobotModel& robot, double impulse);

// A kick from a standing approach: the robot stands still (1 s), the ball lies at rest in
// front of a front paw (run parity picks the paw; seeded placement: 0.15-0.18 m ahead of the
// trunk centre, within +-1 cm of the paw's line), the kick is asked for with the ball's
// position, and the ball is followed until it stops (or 15 s). From a creep (kick_from
// "creep") the robot creeps forward from 0.2 s; at 2.5-3.5 s (seeded) the ball is placed 1 cm
// farther (the creep goes on until the gait halts) and the kick is asked for, the request giving
// the ball's position in the body frame on every tick until the kick plays.
struct KickResult {
  bool kicked = false;          // the kick motion completed
  double travel = 0;            // m, from the ball's start to where it stopped
  double direction_error = 0;   // rad, ball travel against the body axis at the request
  double time_to_contact = -1;  // s, request to the first paw contact (-1: never)
  double time_to_done = -1;     // s, request to the end of the kick motion
  double ball_speed = 0;        // m/s, largest ball speed after the strike
  bool fell = false;            // the trunk tipped over (physics truth)
  double max_tilt = 0;          // rad, the trunk's largest tilt
  Eigen::Vector2d p_BodyBall0 = Eigen::Vector2d::Zero();  // m, where the ball lay
};
KickResult run_kick(const Options& o, const model::RobotModel& robot, int run);

// A ball trapped under the trunk: the robot stands (1 s), the ball is placed between its legs
// (seeded: 0.06 m behind to 0.04 m ahead of the trunk centre, within 2 cm of its axis), the
// gait of the options starts, and the run ends when the ball has left the trunk's footprint
// (more than 0.16 m ahead, 0.15 m behind or 0.11 m aside) or after 15 s.
struct BallUnderResult {
  bool freed = false;
  double time_to_free = -1;  // s, gait start to the ball out of the footprint
  Eigen::Vector2d p_BodyBall0 = Eigen::Vector2d::Zero();    // m, where it was placed
  Eigen::Vector2d p_BodyBallOut = Eigen::Vector2d::Zero();  // m, where it left the footprint
  bool fell = false;
};
BallUnderResult run_ball_under(const Options& o, const model::RobotModel& robot, int run);

}  // namespace qs::gait_trial
