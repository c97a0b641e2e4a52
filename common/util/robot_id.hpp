// A robot's identity (team, number) and the names derived from it. Plain types: the IDL
// counterparts (qs_msg_Team, qs_msg_RobotId) are converted at the process edges, in
// common/dds/convert.hpp.
#pragma once

#include <cstdint>
#include <string>

namespace qs {

constexpr int kMaxRobotNumber = 11;

enum class Team : uint8_t { kRed, kBlue };

struct RobotKey {
  Team team = Team::kRed;
  int number = 1;  // 1..kMaxRobotNumber

  bool operator==(const RobotKey&) const = default;
  auto operator<=>(const RobotKey&) const = default;

  // "red/2"
  std::string name() const;
  // "robot/red/2": the robot's private partition and its participant's name.
  std::string partition() const;
};

// "red" or "blue"; throws std::invalid_argument naming the text otherwise.
Team parse_team(const std::string& text);
const char* team_name(Team team);
Team other_team(Team team);
// Throws std::invalid_argument unless 1 <= number <= kMaxRobotNumber.
RobotKey make_robot_key(const std::string& team, int number);
// Parses "robot/red/2"; false if the text is not a robot partition.
bool parse_robot_partition(const std::string& partition, RobotKey& out);

}  // namespace qs
