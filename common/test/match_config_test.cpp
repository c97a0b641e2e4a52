// The match schema: the referee's section, defaults a silent file gets, the writer's round
// trip and the generated reference page.
#include "common/config/match_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/testing/test_domain.hpp"

namespace qs::config {
namespace {

const std::string kTeam = "teams:\n  red:\n    numbers: [1]\n";

std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/qs_match_config_test_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string load_error(const std::string& path) {
  try {
    load_match_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(MatchConfig, ReadsEveryRefereeKeyFromTheRefereeSection) {
  const auto c = load_match_config(write_tmp(
      "referee.yaml",
      kTeam + "duration: 600\nhalves: 1\nreferee:\n  halftime_s: 0\n  kickoff_pause_s: 1\n"
              "  ball_stuck_s: 20\n  fallen_reset_s: 8\n  lost_after_s: 3\n"
              "  goal_reset_pause_s: 1.5\n  touch_debounce_s: 0.1\n  first_kickoff: blue\n"));
  const RefereeConfig expected{.duration = 600,
                               .halves = 1,
                               .halftime_s = 0,
                               .kickoff_pause_s = 1,
                               .goal_reset_pause_s = 1.5,
                               .ball_stuck_s = 20,
                               .fallen_reset_s = 8,
                               .lost_after_s = 3,
                               .touch_debounce_s = 0.1,
                               .first_kickoff = Team::kBlue};
  const RefereeConfig r = c.referee_rules();
  EXPECT_TRUE(r == expected) << match_config_yaml(c);
  EXPECT_NO_THROW(r.validate());
}

// What a match played before the referee's parameters came from the file: half-time 2 s,
// everything else RefereeConfig's defaults, the match's own length.
TEST(MatchConfig, ASilentFileGetsTheRefereeAMatchHadBefore) {
  const auto c = load_match_config(write_tmp("silent.yaml", kTeam + "duration: 90\n"));
  const RefereeConfig r = c.referee_rules();
  // spelled out, not RefereeConfig{} (whose half-time is 10 s): what a match played
  EXPECT_EQ(r.duration, 90.0);
  EXPECT_EQ(r.halves, 2);
  EXPECT_EQ(r.halftime_s, 2.0);
  EXPECT_EQ(r.kickoff_pause_s, 2.0);
  EXPECT_EQ(r.goal_reset_pause_s, 3.0);
  EXPECT_EQ(r.ball_stuck_s, 15.0);
  EXPECT_EQ(r.fallen_reset_s, 0.0);
  EXPECT_EQ(r.lost_after_s, 2.0);
  EXPECT_EQ(r.touch_debounce_s, 0.2);
  EXPECT_EQ(r.first_kickoff, Team::kRed);
}

TEST(MatchConfig, BallStuckZeroMeansOff) {
  const auto c =
      load_match_config(write_tmp("stuck0.yaml", kTeam + "referee:\n  ball_stuck_s: 0\n"));
  EXPECT_EQ(c.referee_rules().ball_stuck_s, 0.0);
  EXPECT_NO_THROW(c.referee_rules().validate());
}

TEST(MatchConfig, RefereeMistakesNameFileLineKeyAndValue) {
  auto path = write_tmp("halfs.yaml", kTeam + "referee:\n  halfs: 2\n");
  EXPECT_EQ(load_error(path),
            path +
                ":5: unknown key 'referee.halfs' (known: halftime_s, kickoff_pause_s, "
                "goal_reset_pause_s, ball_stuck_s, fallen_reset_s, lost_after_s, "
                "touch_debounce_s, first_kickoff)");
  path = write_tmp("lost.yaml", kTeam + "referee:\n  lost_after_s: -2\n");
  EXPECT_EQ(load_error(path),
            path + ":5: key 'referee.lost_after_s' = '-2': must lie in [0.1, 3600]");
  path = write_tmp("kick.yaml", kTeam + "referee:\n  first_kickoff: green\n");
  EXPECT_EQ(load_error(path),
            path + ":5: key 'referee.first_kickoff' = 'green': must be red or blue");
  path = write_tmp("mode.yaml", kTeam + "mode: fast\n");
  EXPECT_EQ(load_error(path), path + ":4: key 'mode' = 'fast': must be lockstep or realtime");
  path = write_tmp("program.yaml", "teams:\n  blue:\n    program: smart\n");
  EXPECT_EQ(load_error(path), path +
                                  ":3: key 'teams.blue.program' = 'smart': must be learning, "
                                  "fixed, stand or default");
}

TEST(MatchConfig, ValidateChecksTheTableRangesOfAStructBuiltInCode) {
  MatchConfig m;
  m.red.numbers = {1};
  EXPECT_NO_THROW(m.validate());
  m.referee.touch_debounce_s = -1;
  try {
    m.validate();
    FAIL() << "a negative touch_debounce_s was accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "match: referee.touch_debounce_s: -1 must lie in [0, 60] s");
  }
  m = {};
  m.red.numbers = {1};
  m.camera_every = 0;
  EXPECT_THROW(m.validate(), ConfigError);
}

// Every key away from its default, doubles that print long: what the launcher writes, the
// children read back unchanged.
TEST(MatchConfig, WrittenMatchLoadsBackEqual) {
  MatchConfig m;
  m.name = "round trip: a \"quoted\" name";
  m.duration = 0.1 + 0.2;
  m.halves = 3;
  m.seed = kMaxSeed;
  m.mode = ClockMode::kRealtime;
  m.domain = 155;
  m.log = "";
  m.field = "deploy/fields/spotlights.yaml";
  m.robot_model = "/tmp/robot model.yaml";
  m.calibration = "deploy/calibration/spotlights.yaml";
  m.red = {{1, 4, 2}, "learning", "deploy/rules/red.yaml", "my_team"};
  m.blue = {{3}, "fixed", "", ""};
  m.tick = 0.02;
  m.physics_step = 0.002;
  m.camera_rate = 1.0 / 3.0 * 10;
  m.camera_width = 88;
  m.camera_height = 72;
  m.tick_deadline = 7.25;
  m.join_timeout = 33;
  m.start_timeout = 12.5;
  m.referee.halftime_s = 1.0 / 7.0;
  m.referee.kickoff_pause_s = 0;
  m.referee.goal_reset_pause_s = 4.5;
  m.referee.ball_stuck_s = 0;
  m.referee.fallen_reset_s = 6;
  m.referee.lost_after_s = 2.5;
  m.referee.touch_debounce_s = 0.15;
  m.referee.first_kickoff = Team::kBlue;
  m.camera_every = 7;
  m.learning = {150.0, 2999.5, 0.0031, "/tmp/w"};
  const std::string path = write_tmp("written.yaml", match_config_yaml(m));
  MatchConfig back = load_match_config(path);
  EXPECT_EQ(back.file, path);
  back.file = m.file;
  EXPECT_TRUE(back == m) << match_config_yaml(m) << "\nread back as\n" << match_config_yaml(back);
  // and a default match (only its teams set) as well
  MatchConfig d;
  d.red.numbers = {1, 2};
  d.calibration = "deploy/calibration/overhead.yaml";
  MatchConfig d_back = load_match_config(write_tmp("default.yaml", match_config_yaml(d)));
  d_back.file = "";
  EXPECT_TRUE(d_back == d) << match_config_yaml(d);
}

}  // namespace
}  // namespace qs::config
