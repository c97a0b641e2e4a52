#include "sim/referee/lost_robot_rule.hpp"

#include "common/util/check.hpp"
#include "sim/referee/time_limit.hpp"

namespace qs::referee {

LostRobotRule::LostRobotRule(double lost_after_s) : lost_after_s_(lost_after_s) {
  QS_CHECK(lost_after_s > 0);
}

LostUpdate LostRobotRule::update(const std::vector<CommandObservation>& robots) {
  LostUpdate out;
  for (const auto& obs : robots) {
    // an unknown (NaN) age counts as silent
    const bool silent = !(obs.command_age_s < lost_after_s_ - kTimeTolerance);
    const auto [it, first] = lost_.try_emplace(obs.robot, silent);
    if (!first && it->second == silent) continue;
    it->second = silent;
    (silent ? out.lost : out.joined).push_back(obs.robot);
  }
  return out;
}

bool LostRobotRule::is_lost(const RobotKey& robot) const {
  const auto it = lost_.find(robot);
  return it != lost_.end() && it->second;
}

int LostRobotRule::robots_alive() const {
  int n = 0;
  for (const auto& [robot, lost] : lost_) n += lost ? 0 : 1;
  return n;
}

}  // namespace qs::referee
