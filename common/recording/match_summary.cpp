#include "common/recording/match_summary.hpp"

#include <cstdio>
#include <map>

#include "common/dds/cdr.hpp"
#include "common/dds/convert.hpp"
#include "common/recording/log_format.hpp"

namespace qs::recording {

bool is_own_goal(Team scoring, const RobotKey& named) { return named.team != scoring; }

MatchSummary match_summary(const LogReader& log) {
  MatchSummary out;
  std::map<int64_t, std::string> topic_of;
  for (const auto& s : log.streams()) topic_of[s.id] = s.topic;
  std::map<RobotKey, RobotResult> robots;
  std::map<RobotKey, uint32_t> last_tick;
  uint32_t game_tick = 0;
  dds::Decoded<qs_msg_RobotStatus> st;
  dds::Decoded<qs_msg_GameState> game;
  dds::Decoded<qs_msg_RefereeEvent> event;
  const std::vector<std::string> read = {topics::kRobotStatus, topics::kGameState,
                                         topics::kRefereeEvent};
  log.for_each_of(read, [&](const LoggedSample& s) {
    if (topic_of[s.stream] == topics::kRefereeEvent) {
      if (!event.decode(s.cdr, s.size) || event->kind != qs_msg_EVENT_GOAL || !event->has_robot)
        return true;
      const RobotKey who = dds::from_msg(event->robot);
      if (!is_own_goal(dds::from_msg(event->team), who)) return true;
      ++robots[who].own_goals;
      robots[who].robot = who;
      ++(who.team == Team::kRed ? out.own_goals_red : out.own_goals_blue);
      return true;
    }
    if (topic_of[s.stream] == topics::kGameState) {
      if (!game.decode(s.cdr, s.size) || (out.has_game && game->tick < game_tick)) return true;
      out.has_game = true;
      game_tick = game->tick;
      out.score_red = game->score_red;
      out.score_blue = game->score_blue;
      out.match_time = game->match_time;
      out.finished = game->phase == qs_msg_PHASE_FINISHED;
      return true;
    }
    if (!st.decode(s.cdr, s.size)) return true;
    const RobotKey key = dds::from_msg(st->robot);
    // the newest status by tick (a transient-local copy may arrive late)
    if (auto t = last_tick.find(key); t != last_tick.end() && st->tick < t->second) return true;
    last_tick[key] = st->tick;
    RobotResult& r = robots[key];
    r.robot = key;
    r.touches = st->touches;
    r.goals = st->goals;
    r.falls = st->falls;
    r.role_seconds.assign(st->role_seconds._buffer,
                          st->role_seconds._buffer + st->role_seconds._length);
    r.weights.assign(st->rule_weights._buffer, st->rule_weights._buffer + st->rule_weights._length);
    return true;
  });
  const TeamRoleNames roles = recorded_role_names(log);
  for (auto& [key, r] : robots) {
    if (const auto n = roles.find(key.team); n != roles.end()) r.role_names = n->second;
    out.robots.push_back(std::move(r));
  }
  return out;
}

TeamRoleNames recorded_role_names(const LogReader& log) {
  TeamRoleNames out;
  const auto meta = log.match();
  const auto text = meta.find(log_format::kKeyRoleNames);
  if (text == meta.end() || text->second.empty()) return out;
  const nlohmann::json j = nlohmann::json::parse(text->second, nullptr, false);
  if (!j.is_object()) return out;
  for (const Team team : {Team::kRed, Team::kBlue}) {
    const auto names = j.find(team_name(team));
    if (names == j.end() || !names->is_array()) continue;
    for (const auto& n : *names)
      if (n.is_string()) out[team].push_back(n.get<std::string>());
  }
  return out;
}

std::string role_names_text(const TeamRoleNames& names) {
  if (names.empty()) return "";
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [team, list] : names) j[team_name(team)] = list;
  return j.dump();
}

std::string RobotResult::role_name_of(size_t role) const {
  return role < role_names.size() ? role_names[role] : std::string(role_name(role));
}

std::string format_robot_result(const RobotResult& r) {
  char buf[64];
  std::string out = r.robot.name() + ": touches " + std::to_string(r.touches) + ", goals " +
                    std::to_string(r.goals);
  if (r.own_goals > 0) out += ", own goals " + std::to_string(r.own_goals);
  out += ", falls " + std::to_string(r.falls) + "; roles";
  double total = 0;
  for (float t : r.role_seconds) total += t;
  for (size_t i = 0; i < r.role_seconds.size(); ++i)
    if (r.role_seconds[i] > 0) {
      std::snprintf(buf, sizeof buf, " %s %.0f%%", r.role_name_of(i).c_str(),
                    100.0 * r.role_seconds[i] / std::max(total, 1e-9));
      out += buf;
    }
  if (!r.weights.empty()) {
    out += "; weights";
    for (size_t i = 0; i < r.weights.size(); ++i) {
      std::snprintf(buf, sizeof buf, " %.0f", r.weights[i]);
      if (i < r.rule_names.size()) out += (i > 0 ? ", " : " ") + r.rule_names[i];
      out += buf;
    }
  }
  return out;
}

void name_rules(MatchSummary& s, const std::map<Team, std::vector<std::string>>& names) {
  for (auto& r : s.robots)
    if (const auto n = names.find(r.robot.team); n != names.end() && !r.weights.empty())
      r.rule_names = n->second;
}

nlohmann::json robot_result_json(const RobotResult& r) {
  nlohmann::json roles = nlohmann::json::object();
  for (size_t i = 0; i < r.role_seconds.size(); ++i)
    if (r.role_seconds[i] > 0) roles[r.role_name_of(i)] = r.role_seconds[i];
  nlohmann::json weights = nlohmann::json::array();
  for (size_t i = 0; i < r.weights.size(); ++i)
    weights.push_back({{"rule", i < r.rule_names.size() ? nlohmann::json(r.rule_names[i])
                                                        : nlohmann::json(nullptr)},
                       {"weight", r.weights[i]}});
  return {{"robot", r.robot.name()},  {"touches", r.touches}, {"goals", r.goals},
          {"own_goals", r.own_goals}, {"falls", r.falls},     {"role_seconds", roles},
          {"weights", weights}};
}

nlohmann::json match_summary_json(const MatchSummary& s) {
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& r : s.robots) robots.push_back(robot_result_json(r));
  return {{"has_game", s.has_game},
          {"score", {{"red", s.score_red}, {"blue", s.score_blue}}},
          {"own_goals", {{"red", s.own_goals_red}, {"blue", s.own_goals_blue}}},
          {"match_time_s", s.match_time},
          {"finished", s.finished},
          {"robots", robots}};
}

std::string format_robot_results(const MatchSummary& s, const std::string& indent) {
  std::string out;
  for (const auto& r : s.robots) out += indent + format_robot_result(r) + "\n";
  return out;
}

}  // namespace qs::recording
