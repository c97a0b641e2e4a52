// The referee-simulator's physics: the field, the ball and articulated quadrupeds in one
// rigid-body world. ODE lives behind this header (only the .cpp files include it).
//
// Reads:    a FieldModel and a RobotModel (common/model), PhysicsOptions; per robot the
//           servo targets of set_joint_targets(), held until the next call.
// Writes:   per robot RobotSensorData (joint angles and rates, head angles, accelerometer,
//           paw contacts), ground truth (TrunkState, RobotLinkPoses, BallState, camera
//           pose), the robots that touched the ball in the last step, a state hash.
// Frames:   field frame of field_model.hpp (origin at the centre spot, z up); trunk frame
//           of robot_model.hpp (centre of the trunk box, x forward, y left, z up). SI units.
//
// Model (docs/physics.md): per robot 9 bodies: the trunk (with the head rigidly on it: pan
// and tilt are a kinematic transform of the head's collision box and the camera), four
// thighs and four shins (capsules, the shin carries the paw sphere). Each shoulder's rotator
// and elevator is one ODE universal joint, each knee a hinge. The servos are velocity motors:
// joint speed = clamp(gain * (target - angle), +-max_speed) with the joint's max_torque as
// the motor's force limit. A robot does not collide with itself; robots collide with each
// other, the ball, the carpet and the walls. The ball is a solid sphere with rolling
// resistance (deceleration rolling_friction * g on the carpet) and restitution off walls and
// robots. The step is dWorldStep (the exact LCP solver): deterministic, same inputs give a
// bit-identical state.
//
// Errors: bad options and robot indices are programming errors (std::invalid_argument /
// std::out_of_range). Non-finite targets are ignored and counted; a body that becomes
// non-finite resets its robot (or the ball) and is counted in Anomalies, never propagated.
// Threads: one World may be used by one thread at a time; with island_threads > 1 it
// steps with a pool of its own (started in the constructor, joined in the destructor).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/util/pose2.hpp"
#include "common/util/robot_id.hpp"

namespace qs::physics {

using model::kLegJoints;
using model::kLegs;

struct PhysicsOptions {
  double step = 0.005;                // s, fixed time step (two per 10 ms tick)
  double gravity = 9.81;              // m/s^2
  double erp = 0.2;                   // world error reduction (joints), 0..1
  double cfm = 1e-5;                  // world constraint force mixing (joints), >= 0
  double contact_erp = 0.2;           // soft ERP of contacts, 0..1
  double contact_cfm = 1e-4;          // soft CFM of contacts, >= 0
  double surface_layer = 0.0005;      // m, penetration allowed before correction
  double max_correcting_speed = 1.0;  // m/s, cap on the penetration-correction speed
  double robot_friction = 0.5;        // robot-robot and robot-wall contacts (paws use the carpet's)
  double ball_robot_friction = 0.5;
  double ball_wall_friction = 0.1;
  double bounce_min_speed = 0.05;  // m/s, slower impacts do not bounce
  int max_contacts = 4;            // per geom pair
  double fallen_tilt = 0.9;        // rad, trunk z axis this far from vertical = fallen
  // threads that step separate islands (bodies not joined by a joint or a contact: robots
  // apart from each other and the ball) side by side: ODE's own thread pool of
  // island_threads - 1 threads beside the caller. Each island is solved by one thread alone,
  // so the state after a step is the same bit for bit as with 1 thread.
  int island_threads = 1;

  // Throws std::invalid_argument naming the field, its value and the constraint.
  void validate() const;
};

// A rigid pose in the field frame: X_Field<Frame>.
struct Pose3 {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // frame to field
  Eigen::Isometry3d isometry() const;
};

struct BallState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // m, field frame, centre
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s, field frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, field frame
  bool on_ground = false;  // touched the carpet in the last step
};

struct TrunkState {
  Pose3 X_FieldTrunk;                                  // trunk frame (box centre)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, of the trunk origin, field frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, field frame
};

// The robot's own sensors after the last step (what BodySensors carries).
struct RobotSensorData {
  std::array<double, kLegJoints> joint_angle{};             // rad, index 3 * leg + joint
  std::array<double, kLegJoints> joint_velocity{};          // rad/s
  double head_pan = 0;                                      // rad, positive to the left
  double head_tilt = 0;                                     // rad, positive up
  Eigen::Vector3d accelerometer = Eigen::Vector3d::Zero();  // m/s^2, trunk frame, gravity included
  std::array<bool, kLegs> paw_contact{};  // paw touched the carpet in the last step
};

// Field-frame poses of every link, for the renderer and the monitor.
struct RobotLinkPoses {
  Pose3 trunk;                             // trunk frame (centre of the trunk box)
  Pose3 head;                              // head frame (at the neck, after pan and tilt)
  std::array<Pose3, kLegs> thigh;          // capsule centre, capsule axis along the frame's z
  std::array<Pose3, kLegs> shin;           // capsule centre, capsule axis along the frame's z
  std::array<Eigen::Vector3d, kLegs> paw;  // m, paw sphere centres
};

// Cumulative wall-clock cost of step(), split by phase.
struct PhysicsTiming {
  std::uint64_t steps = 0;
  std::uint64_t collision_ns = 0;  // dSpaceCollide and contact-joint creation
  std::uint64_t solver_ns = 0;     // dWorldStep
  std::uint64_t other_ns = 0;      // servos, ball forces, sensors
};

// Survived anomalies, counted (MuJoCo style: a warning and a reset, not a crash).
struct Anomalies {
  std::uint64_t nonfinite_targets = 0;  // joint or head targets ignored
  std::uint64_t nonfinite_inputs = 0;   // ball, pose or impulse arguments ignored
  std::uint64_t robot_resets = 0;       // robots reset because a body became non-finite
  std::uint64_t ball_resets = 0;        // ball reset to the centre spot for the same reason
  std::uint64_t solver_messages = 0;    // ODE warnings during the step (e.g. LCP internal error)
};

class PhysicsWorld {
 public:
  // Builds the carpet, walls, goals and ball (at the centre spot, at rest).
  PhysicsWorld(const model::FieldModel& field, const model::RobotModel& robot,
               const PhysicsOptions& options = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // Adds a robot standing in its stand pose on the carpet at `start`; returns its index
  // (0, 1, ... in call order). Throws std::invalid_argument if the key is already used.
  int add_robot(const RobotKey& key, const Pose2& start);
  int robot_count() const;
  const RobotKey& robot_key(int robot) const;
  // Index of the robot with `key`, -1 if none.
  int find_robot(const RobotKey& key) const;

  // Servo targets, rad, index 3 * leg + joint, held until the next call. Clamped to the
  // joint limits; non-finite values are ignored (the previous target stays).
  void set_joint_targets(int robot, const float leg[kLegJoints], float head_pan, float head_tilt);
  void set_joint_targets(int robot, const std::array<double, kLegJoints>& leg, double head_pan,
                         double head_tilt);

  // Advances the world by options().step.
  void step();
  std::uint64_t step_count() const;
  double time() const;  // s, step_count() * step

  RobotSensorData robot_sensors(int robot) const;
  TrunkState trunk_state(int robot) const;
  RobotLinkPoses link_poses(int robot) const;
  // The head camera (looking along its +x, z up in the image) in the field frame.
  Pose3 camera_pose(int robot) const;
  // Trunk z axis more than options().fallen_tilt from vertical.
  bool is_fallen(int robot) const;
  // Robots whose links touched the ball in the last step, ascending indices.
  const std::vector<int>& ball_touches() const;

  BallState ball_state() const;
  // Puts the ball at `position` with `velocity`; a ball resting on the carpet (centre
  // within 1 mm of the radius) gets the matching rolling spin, otherwise no spin.
  void set_ball(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity);
  void set_ball(const BallState& state);

  // Puts the robot back standing in its stand pose at `pose`, at rest, enabled, not limp,
  // with the stand pose as target.
  void reset_robot(int robot, const Pose2& pose);
  // Puts the robot's trunk at X_FieldTrunk with leg joint angles q (rad, clamped to the
  // limits) and head angles, at rest, enabled, not limp; targets become q. For tests and
  // stand-up scenarios.
  void place_robot(int robot, const Pose3& X_FieldTrunk, const std::array<double, kLegJoints>& q,
                   double head_pan = 0, double head_tilt = 0);
  // Limp: the motors exert no torque (the joint limits still hold).
  void set_limp(int robot, bool limp);
  bool is_limp(int robot) const;
  // A disabled robot is frozen and takes part in no collision (taken off the field);
  // reset_robot() enables it again.
  void set_enabled(int robot, bool enabled);
  bool is_enabled(int robot) const;
  // An impulse, N s, field frame, on the trunk's centre of mass during the next step.
  void apply_impulse(int robot, const Eigen::Vector3d& impulse);

  // FNV-1a over the bit patterns of every body's position, orientation and velocities,
  // the head angles, the servo targets, the robot flags and the step count.
  std::uint64_t state_hash() const;
  const PhysicsTiming& timing() const;
  void reset_timing();
  const Anomalies& anomalies() const;

  const PhysicsOptions& options() const;
  const model::FieldModel& field() const;
  const model::RobotModel& robot_model() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qs::physics
