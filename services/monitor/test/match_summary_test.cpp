// The match's result as a recording tells it: the newest game state and each robot's newest status.
#include "common/recording/match_summary.hpp"

#include <gtest/gtest.h>

#include "common/dds/cdr.hpp"
#include "common/dds/convert.hpp"
#include "common/recording/log_writer.hpp"
#include "services/monitor/test/samples.hpp"
#include "services/monitor/test/test_util.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;
using qs::monitor::test::TempDir;
using qs::monitor::test::zeroed;

namespace {

std::vector<uint8_t> status(RobotKey k, uint32_t tick, uint32_t touches, std::vector<float> roles,
                            std::vector<float> weights) {
  auto s = zeroed<qs_msg_RobotStatus>();
  s.robot = dds::to_msg(k);
  s.tick = tick;
  s.touches = touches;
  s.falls = 1;
  qs_borrow(s.role_seconds, roles.data(), static_cast<uint32_t>(roles.size()));
  qs_borrow(s.rule_weights, weights.data(), static_cast<uint32_t>(weights.size()));
  return dds::cdr_encode(s);
}

}  // namespace

TEST(MatchSummary, TakesTheNewestGameStateAndEachRobotsNewestStatus) {
  TempDir dir;
  const std::string path = dir.file("m.db");
  const RobotKey red{Team::kRed, 2}, blue{Team::kBlue, 1};
  {
    LogWriter log(path);
    const auto game = test::log_stream(1, topics::kGameState, "game");
    const auto rs = test::log_stream(2, topics::kRobotStatus, red.partition());
    const auto bs = test::log_stream(3, topics::kRobotStatus, blue.partition());
    auto g = test::game_state(100);
    g.score_red = 1;
    g.match_time = 1.0;
    log.push({game, 1, 1, dds::cdr_encode(g)});
    log.push({rs, 2, 2, status(red, 100, 4, {0, 1, 3}, {500, 620})});
    g.tick = 200;
    g.score_blue = 2;
    g.match_time = 2.0;
    g.phase = qs_msg_PHASE_FINISHED;
    log.push({game, 3, 3, dds::cdr_encode(g)});
    log.push({bs, 4, 4, status(blue, 200, 1, {1, 0, 0, 0, 0, 3}, {})});
    log.push({rs, 5, 5, status(red, 80, 99, {}, {})});  // older than the one before: ignored
    auto old = test::game_state(150);  // a late copy of an older game state: ignored
    log.push({game, 6, 6, dds::cdr_encode(old)});
    log.push({rs, 7, 7, {0, 1, 0, 0, 3}});  // corrupt: skipped
    // goals: blue scores by red/2 (an own goal), red scores by red/2 (its own goal count)
    const auto ev = test::log_stream(4, topics::kRefereeEvent, "game");
    auto goal = test::referee_event(1);
    goal.kind = qs_msg_EVENT_GOAL;
    goal.has_robot = true;
    goal.robot = dds::to_msg(red);
    goal.team = qs_msg_TEAM_BLUE;
    log.push({ev, 8, 8, dds::cdr_encode(goal)});
    goal.seq = 2;
    goal.team = qs_msg_TEAM_RED;
    log.push({ev, 9, 9, dds::cdr_encode(goal)});
    log.close();
  }
  const MatchSummary s = match_summary(LogReader(path));
  ASSERT_TRUE(s.has_game);
  EXPECT_EQ(s.score_red, 1);
  EXPECT_EQ(s.score_blue, 2);
  EXPECT_DOUBLE_EQ(s.match_time, 2.0);
  EXPECT_TRUE(s.finished);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].robot, red);
  EXPECT_EQ(s.robots[0].touches, 4u);
  EXPECT_EQ(s.robots[0].weights, (std::vector<float>{500, 620}));
  EXPECT_EQ(s.robots[0].own_goals, 1u) << "the goal for red is no own goal";
  EXPECT_EQ(s.own_goals_red, 1);
  EXPECT_EQ(s.own_goals_blue, 0);
  EXPECT_EQ(s.robots[1].robot, blue);
  EXPECT_EQ(s.robots[1].own_goals, 0u);
  const std::string text = format_robot_results(s);
  EXPECT_NE(
      text.find("red/2: touches 4, goals 0, own goals 1, falls 1; roles go_to_ball 25% kicker 75%; "
                "weights 500 620"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("blue/1: touches 1, goals 0, falls 1; roles none 25% search 75%\n"),
            std::string::npos)
      << text;
}

TEST(MatchSummary, NamesTheWeightsByTheirTeamsRules) {
  MatchSummary s;
  RobotResult red, blue;
  red.robot = {Team::kRed, 1};
  red.weights = {500, 620};
  blue.robot = {Team::kBlue, 1};  // a fixed program: no weights, nothing to name
  s.robots = {red, blue};
  name_rules(s, {{Team::kRed, {"shoot", "chase"}}});
  EXPECT_EQ(s.robots[0].rule_names, (std::vector<std::string>{"shoot", "chase"}));
  EXPECT_TRUE(s.robots[1].rule_names.empty());
  EXPECT_NE(format_robot_result(s.robots[0]).find("; weights shoot 500, chase 620"),
            std::string::npos)
      << format_robot_result(s.robots[0]);
  const nlohmann::json j = match_summary_json(s);
  ASSERT_EQ(j["robots"].size(), 2u);
  EXPECT_EQ(j["robots"][0]["weights"][1]["rule"], "chase");
  EXPECT_EQ(j["robots"][0]["weights"][1]["weight"], 620.0);
  EXPECT_TRUE(j["robots"][1]["weights"].empty());
  // the JSON survives a round trip through its text
  EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
}
