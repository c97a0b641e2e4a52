// The referee's parameters: match length, pauses and rule thresholds. A match file's
// `referee:` section holds them (referee_schema(); the length is the match's own `duration`
// and `halves`). All times are simulated seconds. A threshold of 0 switches its rule off
// where noted.
#pragma once

#include <string>

#include "common/config/schema.hpp"
#include "common/util/robot_id.hpp"

namespace qs::config {

struct RefereeConfig {
  double duration = 1200.0;         // s, whole match of playing time (all halves together)
  int halves = 2;                   // 1..9; each lasts duration / halves
  double halftime_s = 10.0;         // s, pause between two halves
  double kickoff_pause_s = 2.0;     // s, robots stand in formation before play starts
  double goal_reset_pause_s = 3.0;  // s, after a goal, before the kick-off reset
  double ball_stuck_s = 15.0;       // s, untouched ball dropped at a neutral spot; 0 = off
  double fallen_reset_s = 0.0;      // s, fallen robot put back standing; 0 = off
  double lost_after_s = 2.0;        // s, without a valid joint command a robot is lost
  double touch_debounce_s = 0.2;    // s, without contact before a robot's touch counts anew
  Team first_kickoff = Team::kRed;  // kicks off the first half

  // Throws std::invalid_argument naming the field, its value and the broken constraint,
  // e.g. "RefereeConfig.halves = 0: must lie in [1, 9]".
  void validate() const;
  bool operator==(const RefereeConfig&) const = default;
};

// The keys of a match file's `referee:` section: every field but duration and halves (the
// match's own), ranges as a match allows them.
const Schema<RefereeConfig>& referee_schema();

}  // namespace qs::config
