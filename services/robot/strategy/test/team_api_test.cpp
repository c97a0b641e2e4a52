// The extension point: a team's roles and predicates by name (team_api.hpp), rule files
// naming them, a Strategy playing them, and the loader's search and refusals
// (team_loader.hpp) with a static team, the example library and a library of another API.
#include "services/robot/strategy/team_api.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "common/config/yaml_config.hpp"
#include "services/robot/strategy/strategy.hpp"
#include "services/robot/strategy/team_loader.hpp"
#include "services/robot/strategy/test/test_files.hpp"

namespace qs::strategy {
namespace {

constexpr double kTeamSpeed = 0.033;  // m/s, what the test role asks for

void register_test_team(TeamRegistry& team) {
  team.add_predicate("always", [](const TeamContext&) { return true; });
  team.add_role("creeper", [](const TeamContext& c) {
    StrategyOutput out;
    out.motion.kind = MotionIntent::Kind::kWalk;
    out.motion.speed = kTeamSpeed;
    out.head = c.behaviours.look_at({1, 0});
    return out;
  });
}
QS_STATIC_TEAM("test_team", register_test_team)

std::string message_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(TeamRegistry, NamesItsRolesAfterTheBuiltInOnesAndRefusesClashes) {
  TeamRegistry team("t");
  register_test_team(team);
  EXPECT_EQ(team.find_role("creeper"), team_role(0));
  EXPECT_EQ(team.find_role("kicker"), Role::kKicker);
  EXPECT_EQ(team.role_name(team_role(0)), "creeper");
  EXPECT_EQ(team.role_names().size(), static_cast<size_t>(kRoleCount + 1));
  EXPECT_EQ(team.find_predicate("always"), 0);
  const RoleBehaviour idle = [](const TeamContext&) { return StrategyOutput{}; };
  EXPECT_EQ(message_of([&] { team.add_role("kicker", idle); }),
            "team library 't': role 'kicker': is the name of a role already");
  EXPECT_EQ(
      message_of([&] { team.add_predicate("see_ball", [](const TeamContext&) { return false; }); }),
      "team library 't': predicate 'see_ball': is the name of a predicate already");
  EXPECT_EQ(message_of([&] { team.add_role("Bad-Name", idle); }),
            "team library 't': role 'Bad-Name': must be made of a-z, 0-9 and _");
  for (int i = 1; i < kMaxTeamRoles; ++i)
    team.add_role(std::string("r").append(std::to_string(i)), idle);
  EXPECT_EQ(message_of([&] { team.add_role("one_more", idle); }),
            "team library 't': role 'one_more': at most 7 roles");
}

TEST(TeamRuleFile, NamesTheLibrarysRolesAndPredicatesOnlyWithIt) {
  testing::TempDir dir;
  const std::string file =
      dir.write("rules.yaml",
                "default_role: creeper\n"
                "rules:\n"
                "  - {name: creep, if: [always, {not: see_ball}], then: creeper}\n");
  const auto team = load_team_library("test_team");
  const RuleSet set = load_rule_set(file, team.get());
  EXPECT_EQ(set.rules[0].role, team_role(0));
  EXPECT_EQ(set.default_role, team_role(0));
  EXPECT_EQ(set.rules[0].condition.text(), "{all: [always, {not: see_ball}]}");
  // without the library the names are unknown, and the message says which are known
  const std::string m = message_of([&] { load_rule_set(file); });
  EXPECT_NE(m.find("rules.yaml:1: key 'default_role' = 'creeper': unknown role"), std::string::npos)
      << m;
}

TEST(TeamStrategy, PlaysTheLibrarysRoleAndCountsItsTimeUnderItsName) {
  testing::TempDir dir;
  const std::string file =
      dir.write("rules.yaml", "rules:\n  - {name: creep, if: always, then: creeper}\n");
  StrategyParams params;
  params.team = load_team_library("test_team");
  config::LearningConfig learning;
  Strategy s({Team::kRed, 2}, model::default_field_model(), ProgramKind::kLearning, file, learning,
             params);
  StrategyOutput out;
  for (int i = 0; i <= 100; ++i)
    out = s.update(StrategyInput{i * 0.01, nullptr, {}, 0, false, false});
  EXPECT_EQ(s.role(), team_role(0));
  EXPECT_EQ(s.role_text(s.role()), "creeper");
  EXPECT_EQ(out.motion.kind, MotionIntent::Kind::kWalk);
  EXPECT_DOUBLE_EQ(out.motion.speed, kTeamSpeed);
  ASSERT_EQ(s.role_times().size(), static_cast<size_t>(kRoleCount + 1));
  EXPECT_NEAR(s.role_time(team_role(0)), 1.0, 1e-9);
}

TEST(TeamLoader, FindsTheExampleLibraryOnTheSearchPath) {
  ASSERT_EQ(setenv("QS_TEAM_PATH", QS_TEST_TEAM_DIR, 1), 0);
  const auto team = load_team_library("my_team");
  unsetenv("QS_TEAM_PATH");
  ASSERT_TRUE(team);
  EXPECT_EQ(team->find_role("sweeper"), team_role(0));
  EXPECT_GE(team->find_predicate("ball_in_opponent_third"), 0);
  // the example's rule file reads with it
  const RuleSet set =
      load_rule_set(testing::source_path("examples/my_team/rules.yaml"), team.get());
  EXPECT_GE(set.find("sweep_behind_the_play"), 0);
}

TEST(TeamLoader, SaysInOneLineWhatIsMissingOrIncompatible) {
  ASSERT_EQ(setenv("QS_TEAM_PATH", "/nonexistent/teams", 1), 0);
  const std::string missing = message_of([] { load_team_library("no_such_team"); });
  unsetenv("QS_TEAM_PATH");
  EXPECT_EQ(missing.rfind("team library 'no_such_team': libno_such_team.so not found (searched "
                          "/nonexistent/teams, ",
                          0),
            0u)
      << missing;
  EXPECT_EQ(missing.find('\n'), std::string::npos);
  const std::string other = message_of([] { load_team_library(QS_TEST_OTHER_ABI_TEAM); });
  EXPECT_NE(other.find("built against another team API (fingerprint 0x1, this program 0x"),
            std::string::npos)
      << other;
  EXPECT_EQ(message_of([] { load_team_library("./nothing/here.so"); }),
            "team library './nothing/here.so': no such file");
}

}  // namespace
}  // namespace qs::strategy
