#include "common/util/robot_id.hpp"

#include <stdexcept>

namespace qs {

std::string RobotKey::name() const { return std::string(team_name(team)) + "/" + std::to_string(number); }

std::string RobotKey::partition() const { return "robot/" + name(); }

qs_msg_RobotId RobotKey::to_msg() const {
  qs_msg_RobotId id;
  id.team = team;
  id.number = static_cast<uint8_t>(number);
  return id;
}

RobotKey RobotKey::from_msg(const qs_msg_RobotId& id) { return RobotKey{id.team, id.number}; }

qs_msg_Team parse_team(const std::string& text) {
  if (text == "red") return qs_msg_TEAM_RED;
  if (text == "blue") return qs_msg_TEAM_BLUE;
  throw std::invalid_argument("unknown team '" + text + "' (expected red or blue)");
}

const char* team_name(qs_msg_Team team) { return team == qs_msg_TEAM_BLUE ? "blue" : "red"; }

qs_msg_Team other_team(qs_msg_Team team) {
  return team == qs_msg_TEAM_BLUE ? qs_msg_TEAM_RED : qs_msg_TEAM_BLUE;
}

RobotKey make_robot_key(const std::string& team, int number) {
  RobotKey k;
  k.team = parse_team(team);
  if (number < 1 || number > kMaxRobotNumber)
    throw std::invalid_argument("robot number " + std::to_string(number) + " is out of range (1.." +
                                std::to_string(kMaxRobotNumber) + ")");
  k.number = number;
  return k;
}

bool parse_robot_partition(const std::string& partition, RobotKey& out) {
  const std::string prefix = "robot/";
  if (partition.rfind(prefix, 0) != 0) return false;
  const auto slash = partition.find('/', prefix.size());
  if (slash == std::string::npos) return false;
  try {
    out = make_robot_key(partition.substr(prefix.size(), slash - prefix.size()),
                         std::stoi(partition.substr(slash + 1)));
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

}  // namespace qs
