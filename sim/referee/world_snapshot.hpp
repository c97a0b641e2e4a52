// What the referee reads each tick: the world after the physics step, as the process
// bridge sees it. Field frame (common/model/field_model.hpp), SI units.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/util/robot_id.hpp"

namespace qs::referee {

struct RobotSnapshot {
  RobotKey robot;
  Eigen::Vector3d trunk_position = Eigen::Vector3d::Zero();  // m, trunk centre, field frame
  double yaw = 0.0;            // rad, heading of the trunk's x axis, counter-clockwise from +x
  bool fallen = false;         // physics: the trunk lies on its side or back
  bool touched_ball = false;   // physics: some body of this robot touched the ball this tick
  double command_age_s = 0.0;  // s since the robot's last valid joint command (bridge)
};

struct WorldSnapshot {
  uint32_t tick = 0;  // physics step number
  double time = 0.0;  // s, simulated since the simulator started; never decreases
  Eigen::Vector3d ball_position = Eigen::Vector3d::Zero();  // m, ball centre, field frame
  Eigen::Vector3d ball_velocity = Eigen::Vector3d::Zero();  // m/s, field frame
  std::vector<RobotSnapshot> robots;  // every robot of the match, each once, any order
};

}  // namespace qs::referee
