// The quadruped's fixed description (deploy/robots/*.yaml), shared by the simulator's
// physics and the robot's kinematics so both agree on geometry and joint conventions.
//
// Frames: trunk frame at the trunk's centre, x forward, y left, z up. SI units.
// Legs (the paper's numbering, docs/paper.md): 0 front left, 1 hind left, 2 hind right, 3 front
// right (counter-clockwise seen from above). Joints per leg, index 3 * leg + j:
//   j = 0 shoulder rotator (pitch): positive swings the paw forward (+x);
//   j = 1 shoulder elevator (roll): positive swings the paw outward, away from the midline;
//   j = 2 knee (pitch): positive swings the shin's paw forward relative to the thigh.
// With all angles zero the thigh and the shin point straight down.
// Chain: hip -> R_pitch(q0) -> R_roll(q1) -> thigh (length thigh) -> knee R_pitch(q2)
//        -> shin (length shin, to the paw sphere's centre).
// The pitch axes are the trunk's y axis (the knee's turns with the thigh), the roll axis
// is the trunk's x axis turned by q0. The trunk frame is the geometric centre of the
// trunk box, not the centre of mass (the head moves that forward).
// Head: the frame sits at neck_position; pan turns it about the trunk's z axis (positive
// to the left), then tilt about the panned y axis (positive raises the camera). With pan
// and tilt zero the head frame is parallel to the trunk frame; the camera looks along the
// head frame's +x from camera_offset.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "common/config/schema.hpp"

namespace qs::model {

constexpr int kLegs = 4;
constexpr int kJointsPerLeg = 3;
constexpr int kLegJoints = kLegs * kJointsPerLeg;
enum Leg { kFrontLeft = 0, kHindLeft = 1, kHindRight = 2, kFrontRight = 3 };

inline bool is_left(int leg) { return leg == kFrontLeft || leg == kHindLeft; }
inline bool is_front(int leg) { return leg == kFrontLeft || leg == kFrontRight; }

struct JointLimits {
  double lower = -1.0;      // rad
  double upper = 1.0;       // rad
  double max_torque = 1.0;  // N m
  double max_speed = 6.0;   // rad/s
};

struct Servo {
  double gain = 60.0;  // 1/s: commanded joint speed = gain * (target - angle), clamped
};

struct RobotModel {
  std::string name = "quadruped";
  // trunk box
  double trunk_length = 0.13;  // m
  double trunk_width = 0.10;   // m
  double trunk_height = 0.06;  // m
  double trunk_mass = 0.75;    // kg
  // head: a box ahead of and above the trunk centre, camera at its front
  Eigen::Vector3d neck_position{0.075, 0.0, 0.035};  // m, trunk frame, pan/tilt axes meet here
  double head_length = 0.06;                         // m
  double head_width = 0.05;                          // m
  double head_height = 0.05;                         // m
  double head_mass = 0.15;                           // kg
  Eigen::Vector3d camera_offset{0.035, 0.0, 0.01};  // m, camera in the head frame (after pan, tilt)
  JointLimits head_pan{-1.6, 1.6, 0.5, 6.0};
  JointLimits head_tilt{-1.2, 0.5, 0.5, 6.0};
  // legs
  double hip_x = 0.055;         // m, |x| of the hips in the trunk frame
  double hip_y = 0.05;          // m, |y| of the hips
  double hip_z = -0.02;         // m, z of the hips
  double thigh_length = 0.065;  // m
  double shin_length = 0.07;    // m, knee to paw centre
  double limb_radius = 0.008;   // m, capsule radius of thigh and shin
  double paw_radius = 0.01;     // m
  double thigh_mass = 0.06;     // kg
  double shin_mass = 0.04;      // kg
  std::array<JointLimits, kJointsPerLeg> leg_limits{{
      {-2.1, 2.1, 1.2, 6.0},  // rotator
      {-0.4, 1.6, 1.2, 6.0},  // elevator
      {-2.3, 1.0, 1.2, 6.0},  // knee
  }};
  Servo servo;
  // the stand pose (per leg q0, q1, q2; the same for every leg)
  std::array<double, kJointsPerLeg> stand_pose{0.7, 0.0, -1.4};

  // Hip of `leg` in the trunk frame.
  Eigen::Vector3d hip(int leg) const;
  // Paw centre of `leg` in the trunk frame for joint angles q (rad).
  Eigen::Vector3d paw_position(int leg, const Eigen::Vector3d& q) const;
  // Knee (thigh end) of `leg` in the trunk frame for joint angles q (rad).
  Eigen::Vector3d knee_position(int leg, const Eigen::Vector3d& q) const;
  // Link frames in the trunk frame: the thigh frame has its origin at the hip, the shin
  // frame at the knee; each link lies along its frame's -z axis, the knee axis is the
  // thigh frame's y axis. All zero angles: both frames parallel to the trunk frame.
  Eigen::Isometry3d thigh_in_trunk(int leg, const Eigen::Vector3d& q) const;
  Eigen::Isometry3d shin_in_trunk(int leg, const Eigen::Vector3d& q) const;
  // Pose of the head frame / the camera in the trunk frame for pan and tilt (rad).
  // The camera frame looks along +x with y to the left of the image and z up.
  Eigen::Isometry3d head_in_trunk(double pan, double tilt) const;
  Eigen::Isometry3d camera_in_trunk(double pan, double tilt) const;
  // Centre of the head box in the head frame: its front face holds the camera.
  Eigen::Vector3d head_box_centre() const;
  // Sum of the trunk, head and leg masses, kg.
  double total_mass() const;
  // Height of the trunk frame above flat ground in the stand pose, m (lowest paw
  // sphere touching the ground).
  double stand_height() const;
  // Throws config::ConfigError naming the field and value when inconsistent.
  void validate(const std::string& file) const;
};

// Loads deploy/robots/NAME.yaml; missing keys keep the defaults above, unknown keys and
// values out of range are errors naming the file, line, key and value.
RobotModel load_robot_model(const std::string& path);
// The keys of a robot file (load, docs/config.md).
const config::Schema<RobotModel>& robot_schema();

}  // namespace qs::model
