// FallenRobotRule: notices falls and, when configured, puts robots back on their feet.
//
// Reads: each tick, the physics' fallen flag of every robot in play (lost robots lie limp
// and are left out by the referee). Parameter: reset_after_s (s; 0, the default, means
// never: robots must get up by themselves). Provides: the robots whose fall starts this
// tick (ROBOT_FALLEN) and those that have lain fallen for reset_after_s (ROBOT_RESET; the
// referee places them standing where they lie).
//
// A reset ends the fall: if the robot is still reported fallen afterwards, that is a new
// fall with a new event.
#pragma once

#include <map>
#include <vector>

#include "common/util/robot_id.hpp"

namespace qs::referee {

struct FallenObservation {
  RobotKey robot;
  bool fallen = false;
};

struct FallenRobotReset {
  RobotKey robot;
  double lay_s = 0.0;  // s, how long it lay fallen
};

struct FallenUpdate {
  std::vector<RobotKey> fell;           // falls starting now
  std::vector<FallenRobotReset> reset;  // to be put back standing now
};

class FallenRobotRule {
 public:
  explicit FallenRobotRule(double reset_after_s);

  // Observations at `time` (s), each robot once; results in input order.
  FallenUpdate update(double time, const std::vector<FallenObservation>& robots);
  // The robot was placed standing or went limp: any running fall is over.
  void forget(const RobotKey& robot) { fallen_since_.erase(robot); }
  bool is_fallen(const RobotKey& robot) const { return fallen_since_.count(robot) > 0; }

 private:
  double reset_after_s_;
  std::map<RobotKey, double> fallen_since_;  // s, start of each running fall
};

}  // namespace qs::referee
