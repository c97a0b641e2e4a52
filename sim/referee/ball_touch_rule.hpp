// BallTouchRule: turns per-tick contact flags into touch episodes.
//
// Reads: each tick, the robots whose bodies touch the ball (physics contact flags).
// Parameter: debounce_s (s). Provides: the robots whose touch episode starts this tick
// (one BALL_TOUCHED event each), the last toucher (for goal attribution), and a per-robot
// "touched since the sensor was last read" flag for the robot's touch sensor.
//
// Episodes: a contact starts a new episode for a robot when that robot's previous
// contact was at least debounce_s earlier (or never happened); contacts closer together
// extend the running episode. A robot dribbling the ball raises one event, not one a tick.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <vector>

#include "common/util/robot_id.hpp"

namespace qs::referee {

class BallTouchRule {
 public:
  explicit BallTouchRule(double debounce_s);

  // `touching`: the robots in contact with the ball at `time` (s), each once; when
  // several touch at once the first becomes the last toucher (the referee orders them by
  // distance to the ball). Returns the robots whose episode starts now, in input order.
  std::vector<RobotKey> update(double time, const std::vector<RobotKey>& touching);

  std::optional<RobotKey> last_toucher() const { return last_toucher_; }
  std::optional<double> last_touch_time() const { return last_touch_time_; }  // s
  // The kick-off reset: the next goal is attributed only to touches after it.
  void forget_last_toucher() { last_toucher_.reset(); }

  // True if `robot` touched the ball since the previous call for it; clears the flag.
  bool take_touched(const RobotKey& robot);

 private:
  double debounce_s_;
  std::map<RobotKey, double> last_contact_;  // s, each robot's latest contact
  std::set<RobotKey> touched_unread_;
  std::optional<RobotKey> last_toucher_;
  std::optional<double> last_touch_time_;
};

}  // namespace qs::referee
