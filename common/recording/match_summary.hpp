// What a recording says about how the match went: the last game state (score, time, half)
// and each robot's last status (touches, goals, falls, role shares, rule weights), read
// from the log (typed through common/dds/cdr.hpp). For `quadsoccer-replay --info` and the
// experiment tools.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/recording/log_reader.hpp"
#include "common/util/robot_id.hpp"

namespace qs::recording {

struct RobotResult {
  RobotKey robot;
  uint32_t touches = 0, goals = 0, falls = 0;
  std::vector<float> role_seconds;  // s per Role (index = Role; names: role_name in game.hpp)
  std::vector<float> weights;       // learned rule weights (empty for non-learning programs)
};

struct MatchSummary {
  bool has_game = false;  // a game state was recorded
  int score_red = 0, score_blue = 0;
  double match_time = 0;            // s of play in the last game state
  bool finished = false;            // the last game state says the match ended
  std::vector<RobotResult> robots;  // by team, then number
};

MatchSummary match_summary(const LogReader& log);

// "red/2: touches 3, goals 0, falls 0; roles kicker 40% search 60%; weights ..." (no newline).
std::string format_robot_result(const RobotResult& r);
// One such line per robot.
std::string format_robot_results(const MatchSummary& s, const std::string& indent = "  ");

}  // namespace qs::recording
