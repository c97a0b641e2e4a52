#include "common/util/robot_id.hpp"

#include <stdexcept>

namespace qs {

std::string RobotKey::name() const {
  return std::string(team_name(team)) + "/" + std::to_string(number);
}

std::string RobotKey::partition() const { return "robot/" + name(); }

Team parse_team(const std::string& text) {
  if (text == "red") return Team::kRed;
  if (text == "blue") return Team::kBlue;
  throw std::invalid_argument("unknown team '" + text + "' (expected red or blue)");
}

const char* team_name(Team team) { return team == Team::kBlue ? "blue" : "red"; }

Team other_team(Team team) { return team == Team::kBlue ? Team::kRed : Team::kBlue; }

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
