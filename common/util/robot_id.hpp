// A robot's identity (team, number) and the names derived from it.
#pragma once

#include <cstdint>
#include <string>

#include "common.h"

namespace qs {

constexpr int kMaxRobotNumber = 11;

struct RobotKey {
  qs_msg_Team team = qs_msg_TEAM_RED;
  int number = 1;  // 1..kMaxRobotNumber

  bool operator==(const RobotKey&) const = default;
  auto operator<=>(const RobotKey&) const = default;

  // "red/2"
  std::string name() const;
  // "robot/red/2": the robot's private partition and its participant's name.
  std::string partition() const;
  qs_msg_RobotId to_msg() const;
  static RobotKey from_msg(const qs_msg_RobotId& id);
};

// "red" or "blue"; throws std::invalid_argument naming the text otherwise.
qs_msg_Team parse_team(const std::string& text);
const char* team_name(qs_msg_Team team);
qs_msg_Team other_team(qs_msg_Team team);
// Throws std::invalid_argument unless 1 <= number <= kMaxRobotNumber.
RobotKey make_robot_key(const std::string& team, int number);
// Parses "robot/red/2"; false if the text is not a robot partition.
bool parse_robot_partition(const std::string& partition, RobotKey& out);

}  // namespace qs
