#include "sim/referee/fallen_robot_rule.hpp"

#include "common/util/check.hpp"
#include "sim/referee/time_limit.hpp"

namespace qs::referee {

FallenRobotRule::FallenRobotRule(double reset_after_s) : reset_after_s_(reset_after_s) {
  QS_CHECK(reset_after_s >= 0);
}

FallenUpdate FallenRobotRule::update(double time, const std::vector<FallenObservation>& robots) {
  FallenUpdate out;
  for (const auto& obs : robots) {
    // standing: any fall is over
    if (!obs.fallen) {
      fallen_since_.erase(obs.robot);
      continue;
    }
    // a fall starts
    const auto [it, started] = fallen_since_.try_emplace(obs.robot, time);
    if (started) out.fell.push_back(obs.robot);
    // lying long enough to be put back (never when switched off)
    const double lay = time - it->second;
    if (reset_after_s_ > 0 && reached(lay, reset_after_s_)) {
      out.reset.push_back({obs.robot, lay});
      fallen_since_.erase(it);
    }
  }
  return out;
}

}  // namespace qs::referee
