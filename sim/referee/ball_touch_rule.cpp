#include "sim/referee/ball_touch_rule.hpp"

#include "common/util/check.hpp"
#include "sim/referee/time_limit.hpp"

namespace qs::referee {

BallTouchRule::BallTouchRule(double debounce_s) : debounce_s_(debounce_s) {
  QS_CHECK(debounce_s >= 0);
}

std::vector<RobotKey> BallTouchRule::update(double time, const std::vector<RobotKey>& touching) {
  std::vector<RobotKey> started;
  for (const RobotKey& robot : touching) {
    // a new episode after a long enough gap since this robot's previous contact
    const auto it = last_contact_.find(robot);
    if (it == last_contact_.end() || reached(time - it->second, debounce_s_))
      started.push_back(robot);
    last_contact_[robot] = time;
    touched_unread_.insert(robot);
  }
  if (!touching.empty()) {
    last_toucher_ = touching.front();
    last_touch_time_ = time;
  }
  return started;
}

bool BallTouchRule::take_touched(const RobotKey& robot) { return touched_unread_.erase(robot) > 0; }

}  // namespace qs::referee
