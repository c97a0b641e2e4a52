// LostRobotRule: tells live robots from silent ones.
//
// Reads: each tick, every robot's time since its last valid joint command (s, from the
// process bridge). Parameter: lost_after_s (s). Provides: robots turning silent (age >=
// lost_after_s: ROBOT_LOST, made limp; the match goes on) and robots turning live
// (ROBOT_JOINED, revived).
//
// A robot's first observation decides its starting state and is reported like a change:
// live robots join, silent ones are lost. Robots missing from an observation keep their
// state.
#pragma once

#include <map>
#include <vector>

#include "common/util/robot_id.hpp"

namespace qs::referee {

struct CommandObservation {
  RobotKey robot;
  double command_age_s = 0.0;  // s since the robot's last valid joint command
};

struct LostUpdate {
  std::vector<RobotKey> lost;    // turned silent now
  std::vector<RobotKey> joined;  // turned live now (first seen, or back after being lost)
};

class LostRobotRule {
 public:
  explicit LostRobotRule(double lost_after_s);

  // Each robot at most once; results in input order.
  LostUpdate update(const std::vector<CommandObservation>& robots);

  bool is_lost(const RobotKey& robot) const;  // false for a robot never observed
  int robots_alive() const;
  int robots_known() const { return static_cast<int>(lost_.size()); }

 private:
  double lost_after_s_;
  std::map<RobotKey, bool> lost_;  // every robot observed: true while silent
};

}  // namespace qs::referee
