// What a recording says about how the match went: the last game state (score, time, half),
// each robot's last status (touches, goals, falls, role shares, rule weights) and the own
// goals of the referee's GOAL events (a GOAL naming a robot of the other team), read
// from the log (typed through common/dds/cdr.hpp). For `quadsoccer-replay --info` and the
// experiment tools.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/recording/log_reader.hpp"
#include "common/util/robot_id.hpp"

namespace qs::recording {

struct RobotResult {
  RobotKey robot;
  uint32_t touches = 0, goals = 0, falls = 0;
  uint32_t own_goals = 0;               // goals into its own team's goal (not in `goals`)
  std::vector<float> role_seconds;      // s per Role (index = Role; names: role_name in game.hpp)
  std::vector<float> weights;           // learned rule weights (empty for non-learning programs)
  std::vector<std::string> rule_names;  // the rule of each weight, when known (else empty)
  // the names of the role indices when the team plays a team library's roles (the launcher
  // knows them); empty: role_name() (a library's roles then read team_1 ...)
  std::vector<std::string> role_names;
  std::string role_name_of(size_t role) const;
};

struct MatchSummary {
  bool has_game = false;  // a game state was recorded
  int score_red = 0, score_blue = 0;
  int own_goals_red = 0, own_goals_blue = 0;  // own goals by each team's robots (in the score
                                              // of the other team, never in a robot's goals)
  double match_time = 0;                      // s of play in the last game state
  bool finished = false;                      // the last game state says the match ended
  std::vector<RobotResult> robots;            // by team, then number
};

// Each robot's role_names are the recording's (recorded_role_names) for a team library.
MatchSummary match_summary(const LogReader& log);

// A team library's role names by team (every role value in order, built-in ones first).
using TeamRoleNames = std::map<Team, std::vector<std::string>>;
// The role names the recording holds (its role_names key, written by the monitor from the
// match's team libraries); empty when it has none or they do not parse.
TeamRoleNames recorded_role_names(const LogReader& log);
// The role_names key's text: {"red": [...], "blue": [...]}; "" when `names` is empty.
std::string role_names_text(const TeamRoleNames& names);
bool is_own_goal(Team scoring, const RobotKey& named);

// Gives each robot's weights the rule names of its team (Team -> names by weight index).
void name_rules(MatchSummary& s, const std::map<Team, std::vector<std::string>>& names);

// "red/2: touches 3, goals 0, falls 0; roles kicker 40% search 60%; weights
// shoot_when_goal_in_view 500, play_ball_at_feet 620, ..." (no newline; "weights 500 620"
// when the rules are not named); ", own goals N" follows the goals when N > 0.
// A GOAL event names an own goal when its robot is not of the scoring team.
std::string format_robot_result(const RobotResult& r);
// One such line per robot.
std::string format_robot_results(const MatchSummary& s, const std::string& indent = "  ");

// The same as JSON: {"robot", "touches", "goals", "own_goals", "falls", "role_seconds":
// {role: s}, "weights": [{"rule": name or null, "weight": w}, ...]}.
nlohmann::json robot_result_json(const RobotResult& r);
// {"has_game", "score": {"red", "blue"}, "own_goals": {"red", "blue"}, "match_time_s",
// "finished", "robots": [robot_result_json, ...]}.
nlohmann::json match_summary_json(const MatchSummary& s);

}  // namespace qs::recording
