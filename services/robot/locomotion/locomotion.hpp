// The locomotion module: turns MotionRequests into joint targets every servo period and
// reports MotionInfo (the paper: the highest-priority thread, and the monitoring-and-recovery
// duty that pre-empts it on a fall).
//
// Reads: the latest MotionRequest (set_request, any time); per tick dt (s) and, when
// available, the accelerometer (m/s^2, trunk frame, gravity included).
// Uses from the previous tick: the gait generator's paw positions, the head angles, the
// fall detector's filter, the motion being played.
// Provides: JointCommand (12 leg joint targets, index 3 * leg + joint, rad; head pan and
// tilt, rad) every tick; MotionInfo (gait, phase, pending transition and its delays,
// odometry since the last take, head angles, fall state, anomaly counters).
// Parameters: LocomotionParameters below.
//
// Supervision: on a detected fall the gait is dropped, the legs hold for fall_settle_time,
// then the stand-up for the side the robot lies on plays; lying on its back it first rolls
// onto its right side (make_roll_over) and tries again from there. Lying on the front or
// rear has no procedure: the robot stays down and reports it. After a stand-up the robot
// stands and follows the request again; if it is still down, it tries again. A kick request stops
// the gait and kicks once from the stand; it is latched (later requests wait until it has
// played) and only a fall drops it, counted in MotionInfo with the reason. Anomalies (non-positive
// or NaN dt, NaN accelerometer, unreachable paw targets) are counted in MotionInfo and survived.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "common/model/robot_model.hpp"
#include "services/robot/locomotion/fall_detector.hpp"
#include "services/robot/locomotion/gait_generator.hpp"
#include "services/robot/locomotion/gait_parameters.hpp"
#include "services/robot/locomotion/head_control.hpp"
#include "services/robot/locomotion/keyframe_motion.hpp"
#include "services/robot/locomotion/leg_kinematics.hpp"
#include "services/robot/locomotion/motion_request.hpp"

namespace qs::locomotion {

struct LocomotionParameters {
  GaitParameters gait;
  HeadParameters head;
  FallDetectorParameters fall;
  KickParameters kick;
  StandUpParameters stand_up;
  bool fall_recovery = true;      // false: never leave the gait on a fall (tests, odometry mode)
  double fall_settle_time = 0.5;  // s, legs hold after a fall before the stand-up
  double recover_time = 0.6;      // s, move back to the stand if the robot is upright again
  void validate(const model::RobotModel& model) const;
};

// What goes to the servos for one tick.
struct JointCommand {
  LegJoints legs{};        // rad, index 3 * leg + joint (robot_model.hpp)
  double head_pan = 0.0;   // rad, positive left
  double head_tilt = 0.0;  // rad, positive up
};

class Locomotion {
 public:
  explicit Locomotion(const model::RobotModel& model, const LocomotionParameters& params = {});
  Locomotion(const Locomotion&) = delete;  // the generator points at our kinematics
  Locomotion& operator=(const Locomotion&) = delete;

  void set_request(const MotionRequest& request);
  // One servo period of dt seconds.
  const JointCommand& tick(double dt, const std::optional<Eigen::Vector3d>& accelerometer = {});

  const JointCommand& command() const { return command_; }
  MotionInfo info() const;        // the odometry since the last take, not consumed
  MotionInfo take_motion_info();  // the same, and the odometry restarts

  // The gait's stand pose joint angles (IK of the stand footholds).
  const LegJoints& stand_joints() const { return stand_; }
  const GaitGenerator& gait() const { return gait_; }
  const GaitGeometry& geometry() const { return geometry_; }
  const LegKinematics& kinematics() const { return kinematics_; }
  const FallDetector& fall_detector() const { return fall_; }
  const LocomotionParameters& parameters() const { return params_; }

 private:
  GaitSpec gait_spec(const MotionRequest& r) const;
  void legs_from_gait();
  void enter_fallen();
  void start_kick(double dt);

  LocomotionParameters params_;
  LegKinematics kinematics_;
  GaitGeometry geometry_;
  GaitGenerator gait_;
  HeadControl head_;
  FallDetector fall_;
  LegJoints stand_{};
  MotionRequest request_;
  bool kick_wanted_ = false;    // latched until the kick starts (or a fall drops it)
  MotionRequest kick_request_;  // the kick's leg and the ball's line, the latest asked for
  Activity activity_ = Activity::kGait;
  enum class Script { kKick, kStandUp, kRollOver, kTipOver, kRecover };
  KeyframeMotion motion_;  // the scripted motion playing
  Script script_ = Script::kKick;
  double fallen_time_ = 0.0;
  bool recovering_ = false;  // between a detected fall and the detector's all-clear
  Eigen::Isometry2d odometry_ = Eigen::Isometry2d::Identity();
  JointCommand command_;
  int falls_ = 0;
  int stand_up_attempts_ = 0;
  int kicks_ = 0;
  int kicks_requested_ = 0;
  int kicks_dropped_ = 0;
  KickDrop last_kick_drop_ = KickDrop::kNone;
  int unreachable_ = 0;
  int rejected_ = 0;
};

}  // namespace qs::locomotion
