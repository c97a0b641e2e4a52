// What a head camera can see at one instant, as plain data: the ball and the robots' link
// poses. The field's fixed parts (carpet, walls, goals, beacons, lights) come from the
// FieldModel the renderer was built with. No physics here: the simulator converts its
// RobotLinkPoses into SceneRobot, and tools build scenes from joint angles
// (robot_in_pose) for data sets of random robot, ball and head poses.
//
// Frames: field frame of field_model.hpp (origin at the centre spot, x toward the blue
// goal, z up); link frames of robot_model.hpp. Poses are named X_Field<Frame>. SI units.
// Label: which object a pixel of the label image shows (camera_renderer.hpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/util/robot_id.hpp"

namespace qs::render {

using model::kLegJoints;
using model::kLegs;

using qs::Team;

// One byte per pixel of the label image: the object the pixel's ray hits first.
enum class Label : uint8_t {
  kNone = 0,        // nothing modelled: the dim room beyond the field
  kCarpet = 1,      // the green carpet, including the floor inside the goals
  kLine = 2,        // white field lines (RenderOptions::field_lines)
  kWall = 3,        // white walls, tops included
  kFloor = 4,       // the floor outside the walls
  kGoalYellow = 5,  // back and side walls of the yellow goal
  kGoalBlue = 6,
  kBall = 7,
  kRobotRed = 8,      // trunk and head (the uniform) of a red robot
  kRobotBlue = 9,     // trunk and head of a dark-blue robot
  kRobotLeg = 10,     // thighs, shins and paws of any robot (dark grey, not in uniform colour)
  kBeaconPole = 11,   // the white post under a beacon's bands
  kBeaconFirst = 16,  // beacon bands: beacon_label(id, top), 16..27
  kBeaconLast = 27,
};

// The label of beacon `id` (1..6)'s top (or bottom) band: 16 + 2 (id - 1) + (top ? 0 : 1).
constexpr Label beacon_label(int id, bool top) {
  return static_cast<Label>(static_cast<int>(Label::kBeaconFirst) + 2 * (id - 1) + (top ? 0 : 1));
}
constexpr bool is_beacon(Label l) { return l >= Label::kBeaconFirst && l <= Label::kBeaconLast; }
// For a beacon label: its beacon id 1..6 and whether it is the top band.
constexpr int beacon_id(Label l) {
  return (static_cast<int>(l) - static_cast<int>(Label::kBeaconFirst)) / 2 + 1;
}
constexpr bool is_top_band(Label l) {
  return (static_cast<int>(l) - static_cast<int>(Label::kBeaconFirst)) % 2 == 0;
}
// "none", "carpet", ..., "beacon-3-top"; "?" for a value that is no label.
const char* label_name(Label l);

// A robot's links in the field frame, as PhysicsWorld::link_poses() gives them.
struct SceneRobot {
  Team team = Team::kRed;
  // centre of the trunk box; the head frame (at the neck, after pan and tilt)
  Eigen::Isometry3d X_FieldTrunk = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_FieldHead = Eigen::Isometry3d::Identity();
  // capsule centres, the capsule's axis along the frame's z (hip-knee, knee-paw)
  std::array<Eigen::Isometry3d, kLegs> X_FieldThigh{};
  std::array<Eigen::Isometry3d, kLegs> X_FieldShin{};
  std::array<Eigen::Vector3d, kLegs> paw{};  // m, paw sphere centres
};

struct Scene {
  bool has_ball = true;
  Eigen::Vector3d ball = Eigen::Vector3d(0, 0, 0.04);  // m, centre of the ball, field frame
  std::vector<SceneRobot> robots;
};

// The links of a robot whose trunk is at X_FieldTrunk with leg angles q (rad, index
// 3 * leg + joint) and head pan and tilt (rad), by the model's forward kinematics.
SceneRobot robot_in_pose(const model::RobotModel& robot, Team team,
                         const Eigen::Isometry3d& X_FieldTrunk,
                         const std::array<double, kLegJoints>& q, double pan = 0, double tilt = 0);
// The trunk pose of a robot standing level in its stand pose at (x, y) m with heading
// theta (rad, counter-clockwise from field +x).
Eigen::Isometry3d standing_trunk_pose(const model::RobotModel& robot, double x, double y,
                                      double theta);
// A robot standing in its stand pose (robot_in_pose at standing_trunk_pose).
SceneRobot standing_robot(const model::RobotModel& robot, Team team, double x, double y,
                          double theta, double pan = 0, double tilt = 0);
// The head camera of a robot: X_FieldTrunk * camera_in_trunk(pan, tilt).
Eigen::Isometry3d camera_pose(const model::RobotModel& robot, const Eigen::Isometry3d& X_FieldTrunk,
                              double pan, double tilt);
// A camera at `eye` looking at `target` (m, field frame) with the image's up as close to
// field +z as possible (x toward the target, y to the left). eye != target, and the view
// must not be vertical.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

}  // namespace qs::render
