#include "services/robot/strategy/rule_set.hpp"

#include <gtest/gtest.h>

#include <set>

#include "common/config/yaml_config.hpp"
#include "services/robot/strategy/test/test_files.hpp"

namespace qs::strategy {
namespace {

class RuleFileTest : public ::testing::Test {
 protected:
  std::string write(const std::string& text) { return dir_.write("rules.yaml", text); }
  // The error message for a file, "" if it loads.
  std::string error(const std::string& text) {
    try {
      load_rule_set(write(text));
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  }
  testing::TempDir dir_;
};

Situation situation(std::initializer_list<Predicate> flags,
                    std::optional<double> ball = std::nullopt, std::vector<double> partners = {},
                    std::vector<double> opponents = {}) {
  Situation s;
  for (Predicate p : flags) s.set(p, true);
  s.ball_distance = ball;
  s.partner_distances = std::move(partners);
  s.opponent_distances = std::move(opponents);
  return s;
}

TEST(RuleSetTest, RedRuleFileLoadsWithAboutTwentyRulesCoveringEveryRole) {
  const RuleSet set = load_rule_set(testing::source_path("deploy/rules/red.yaml"));
  EXPECT_GE(set.rules.size(), 18u);
  EXPECT_LE(set.rules.size(), 24u);
  EXPECT_EQ(set.initial_weight, 500);
  EXPECT_EQ(set.default_role, Role::kSearch);
  EXPECT_EQ(set.fire, FireReading::kSelected);
  std::set<Role> roles;
  for (const Rule& r : set.rules) roles.insert(r.role);
  EXPECT_EQ(roles.size(), 8u) << "every role of the paper should be reachable";
}

TEST_F(RuleFileTest, ConditionsCombineConjunctionDisjunctionNegationAndIntervals) {
  const RuleSet set = load_rule_set(write(R"(
rules:
  - name: near_and_seen
    if: {all: [see_ball, {ball_distance: [0, 0.4]}]}
    then: go_to_ball
  - name: list_is_all
    if: [in_own_half, {not: see_opponent}]
    then: defender
  - name: either
    if: {any: [partner_closest, {opponent_distance: [0.2, .inf]}]}
    then: interceptor
  - name: single
    if: closest_to_ball
    then: kicker
)"));
  ASSERT_EQ(set.rules.size(), 4u);
  EXPECT_EQ(set.rules[0].line, 3);
  EXPECT_EQ(set.rules[0].condition.text(), "{all: [see_ball, {ball_distance: [0, 0.4]}]}");
  EXPECT_EQ(set.rules[1].condition.text(), "{all: [in_own_half, {not: see_opponent}]}");
  EXPECT_EQ(set.rules[2].condition.text(),
            "{any: [partner_closest, {opponent_distance: [0.2, .inf]}]}");
  EXPECT_EQ(set.rules[2].role, Role::kInterceptor);
  EXPECT_EQ(set.find("single"), 3);
  EXPECT_EQ(set.find("nothing"), -1);

  const Condition& near = set.rules[0].condition;
  EXPECT_TRUE(near.holds(situation({Predicate::kSeeBall}, 0.4)));  // closed interval
  EXPECT_TRUE(near.holds(situation({Predicate::kSeeBall}, 0.0)));
  EXPECT_FALSE(near.holds(situation({Predicate::kSeeBall}, 0.41)));
  EXPECT_FALSE(near.holds(situation({}, 0.2)));                // not seen
  EXPECT_FALSE(near.holds(situation({Predicate::kSeeBall})));  // distance unknown

  const Condition& own = set.rules[1].condition;
  EXPECT_TRUE(own.holds(situation({Predicate::kInOwnHalf})));
  EXPECT_FALSE(own.holds(situation({Predicate::kInOwnHalf, Predicate::kSeeOpponent})));

  const Condition& either = set.rules[2].condition;
  EXPECT_TRUE(either.holds(situation({Predicate::kPartnerClosest})));
  EXPECT_TRUE(
      either.holds(situation({}, std::nullopt, {}, {0.1, 3.0})));  // some opponent at >= 0.2
  EXPECT_FALSE(either.holds(situation({}, std::nullopt, {}, {0.1})));
  EXPECT_FALSE(either.holds(situation({})));
}

TEST_F(RuleFileTest, TopLevelSettings) {
  const RuleSet set =
      load_rule_set(write("initial_weight: 250\ndefault_role: withdraw\nfire: triggered\n"
                          "selection: proportional\nrules:\n"
                          "  - {name: a, if: see_ball, then: goalie}\n"));
  EXPECT_EQ(set.initial_weight, 250);
  EXPECT_EQ(set.default_role, Role::kWithdraw);
  EXPECT_EQ(set.fire, FireReading::kTriggered);
  EXPECT_EQ(set.selection, SelectionPolicy::kProportional);
  EXPECT_EQ(load_rule_set(write("rules: [{name: a, if: see_ball, then: kicker}]\n")).selection,
            SelectionPolicy::kHighest);
}

TEST_F(RuleFileTest, ErrorsNameFileLineKeyAndValue) {
  const std::string f = (dir_.path() / "rules.yaml").string();
  const std::string head = "rules:\n  - name: a\n    if: ";
  const auto rule = [&](const std::string& cond, const std::string& role = "kicker") {
    return error(head + cond + "\n    then: " + role + "\n");
  };
  EXPECT_EQ(
      rule("see_bal"),
      f + ":3: key 'rules[0].if' = 'see_bal': unknown predicate (known: see_ball, see_opponent, "
          "see_partner, see_opponent_goal, see_own_goal, in_own_half, in_opponent_half, "
          "closest_to_ball, partner_closest, opponent_closest, {ball_distance: [lo, hi]}, "
          "{partner_distance: [lo, hi]}, {opponent_distance: [lo, hi]}, {all: [...]}, {any: "
          "[...]}, "
          "{not: ...})");
  EXPECT_EQ(
      rule("see_ball", "striker"),
      f + ":4: key 'rules[0].then' = 'striker': unknown role (known: go_to_ball, kicker, defender, "
          "intercept, search, withdraw, interceptor, goalie)");
  EXPECT_EQ(rule("ball_distance"),
            f + ":3: key 'rules[0].if' = 'ball_distance': needs an interval: "
                "{ball_distance: [lo, hi]}");
  EXPECT_EQ(
      rule("{ball_distance: [0.5, 0.2]}"),
      f + ":3: key 'rules[0].if.ball_distance[1]' = '0.2': must be >= the interval's start 0.5");
  EXPECT_EQ(rule("{ball_distance: [-1, 0.2]}"),
            f + ":3: key 'rules[0].if.ball_distance[0]' = '-1': must be a finite number >= 0");
  EXPECT_EQ(rule("{ball_distance: [0.5]}"),
            f + ":3: key 'rules[0].if.ball_distance': must be an interval [lo, hi] in m");
  EXPECT_EQ(rule("{ball_distance: [0, near]}"),
            f + ":3: key 'rules[0].if.ball_distance[1]' = 'near': must be a number");
  EXPECT_EQ(rule("{all: []}"),
            f + ":3: key 'rules[0].if.all': must be a non-empty list of conditions");
  EXPECT_NE(rule("{all: [see_ball, {nor: see_ball}]}")
                .find(":3: key 'rules[0].if.all[1].nor' = 'nor': unknown condition"),
            std::string::npos)
      << rule("{all: [see_ball, {nor: see_ball}]}");
  EXPECT_NE(rule("{not: see_ball, any: [see_ball]}")
                .find("must be a predicate name or a map with one key"),
            std::string::npos);
  EXPECT_EQ(error("rules:\n  - name: a\n    then: kicker\n"),
            f + ":2: key 'rules[0].if': is required");
  EXPECT_EQ(error("rules:\n  - name: a\n    if: see_ball\n"),
            f + ":2: key 'rules[0].then': is required");
  EXPECT_EQ(error("rules:\n  - name: a\n    if: see_ball\n    then: kicker\n    weight: 3\n"),
            f + ":5: unknown key 'rules[0].weight' (known: name, if, then)");
  EXPECT_EQ(error("rules:\n  - {name: a, if: see_ball, then: kicker}\n  - {name: a, if: see_ball, "
                  "then: search}\n"),
            f + ":3: key 'rules[1].name' = 'a': is the name of an earlier rule");
  EXPECT_EQ(error("rules:\n  - {name: Big Rule, if: see_ball, then: kicker}\n"),
            f + ":2: key 'rules[0].name' = 'Big Rule': must be made of a-z, 0-9 and _");
  EXPECT_EQ(error("rules: []\n"), f + ":1: key 'rules': must be a non-empty list of rules");
  EXPECT_EQ(error("default_role: none\nrules: [{name: a, if: see_ball, then: kicker}]\n"),
            f + ":1: key 'default_role' = 'none': unknown role (known: go_to_ball, kicker, "
                "defender, intercept, "
                "search, withdraw, interceptor, goalie)");
  EXPECT_EQ(error("fire: always\nrules: [{name: a, if: see_ball, then: kicker}]\n"),
            f + ":1: key 'fire' = 'always': must be selected or triggered");
  EXPECT_EQ(error("selection: best\nrules: [{name: a, if: see_ball, then: kicker}]\n"),
            f + ":1: key 'selection' = 'best': must be highest or proportional");
  EXPECT_EQ(
      error("rulez: []\n"),
      f + ":1: unknown key 'rulez' (known: initial_weight, default_role, fire, selection, rules)");
  EXPECT_NE(
      error("rules: [{name: a, if: [see_ball, then: kicker}]\n").find(f + ":1: malformed YAML"),
      std::string::npos);
  std::string many = "rules:\n";
  for (int i = 0; i <= kMaxRules; ++i)
    many += "  - {name: r" + std::to_string(i) + ", if: see_ball, then: kicker}\n";
  EXPECT_EQ(error(many), f + ":2: key 'rules': holds 65 rules, at most 64");
}

}  // namespace
}  // namespace qs::strategy
