#include "sim/referee/referee_config.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace qs::referee {
namespace {

std::string validate_error(const RefereeConfig& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

RefereeConfig load(const std::string& yaml) {
  return load_referee_config(config::MapReader(YAML::Load(yaml), "rules.yaml"));
}

std::string load_error(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RefereeConfig, DefaultsAreValid) {
  const RefereeConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.ball_stuck_s, 15.0);
  EXPECT_EQ(c.fallen_reset_s, 0.0);
  EXPECT_EQ(c.lost_after_s, 2.0);
  EXPECT_EQ(c.halves, 2);
}

TEST(RefereeConfig, ValidateNamesFieldValueAndConstraint) {
  RefereeConfig c;
  c.halves = 0;
  EXPECT_EQ(validate_error(c), "RefereeConfig.halves = 0: must lie in [1, 9]");
  c = {};
  c.lost_after_s = 0;
  EXPECT_EQ(validate_error(c), "RefereeConfig.lost_after_s = 0: must be > 0");
  c = {};
  c.ball_stuck_s = -1;
  EXPECT_EQ(validate_error(c), "RefereeConfig.ball_stuck_s = -1: must be >= 0");
  c = {};
  c.duration = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validate_error(c), "RefereeConfig.duration = nan: must be finite");
}

TEST(RefereeConfig, LoadsKeysFromYaml) {
  const auto c = load(
      "duration: 600\nhalves: 1\nhalftime_s: 0\nkickoff_pause_s: 1\nball_stuck_s: 20\n"
      "fallen_reset_s: 8\nlost_after_s: 3\ngoal_reset_pause_s: 1.5\ntouch_debounce_s: 0.1\n"
      "first_kickoff: blue\n");
  EXPECT_EQ(c.duration, 600.0);
  EXPECT_EQ(c.halves, 1);
  EXPECT_EQ(c.halftime_s, 0.0);
  EXPECT_EQ(c.kickoff_pause_s, 1.0);
  EXPECT_EQ(c.ball_stuck_s, 20.0);
  EXPECT_EQ(c.fallen_reset_s, 8.0);
  EXPECT_EQ(c.lost_after_s, 3.0);
  EXPECT_EQ(c.goal_reset_pause_s, 1.5);
  EXPECT_EQ(c.touch_debounce_s, 0.1);
  EXPECT_EQ(c.first_kickoff, Team::kBlue);
  // missing keys keep their defaults
  const auto d = load("halves: 4\n");
  EXPECT_EQ(d.halves, 4);
  EXPECT_EQ(d.duration, RefereeConfig{}.duration);
}

TEST(RefereeConfig, LoadRejectsUnknownKeysAndBadValuesWithFileAndLine) {
  EXPECT_EQ(load_error("duration: 600\nhalfs: 2\n"),
            "rules.yaml:2: unknown key 'halfs' (known: duration, halves, halftime_s, "
            "kickoff_pause_s, goal_reset_pause_s, ball_stuck_s, fallen_reset_s, lost_after_s, "
            "touch_debounce_s, first_kickoff)");
  EXPECT_EQ(load_error("lost_after_s: -2\n"),
            "rules.yaml:1: key 'lost_after_s' = '-2': must lie in [1e-09, 1e+07]");
  EXPECT_EQ(load_error("halves: 0\n"), "rules.yaml:1: key 'halves' = '0': must lie in [1, 9]");
  EXPECT_EQ(load_error("first_kickoff: green\n"),
            "rules.yaml:1: key 'first_kickoff' = 'green': must be red or blue");
}

}  // namespace
}  // namespace qs::referee
