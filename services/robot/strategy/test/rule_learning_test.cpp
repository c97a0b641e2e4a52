#include "services/robot/strategy/rule_learning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/config/yaml_config.hpp"
#include "services/robot/strategy/test/test_files.hpp"

namespace qs::strategy {
namespace {

LearningParams params(double C = 150, double epsilon = 0.003,
                      FireReading fire = FireReading::kSelected) {
  LearningParams p;
  p.C = C;
  p.B = 3000;
  p.epsilon = epsilon;
  p.fire = fire;
  return p;
}

TEST(RuleLearningTest, UnfiredRuleDecaysTo500TimesOneMinusEpsilonToTheN) {
  RuleLearner learner(3, params());
  const std::vector<bool> nothing(3, false);
  for (int n = 1; n <= 1000; ++n) {
    learner.cycle(nothing);
    if (n == 1 || n == 10 || n == 300 || n == 1000) {
      const double expected = 500.0 * std::pow(1.0 - 0.003, n);
      for (double w : learner.weights())
        EXPECT_NEAR(w, expected, 1e-12 * expected) << "after " << n << " cycles";
    }
  }
  EXPECT_EQ(learner.selected(), -1);
}

TEST(RuleLearningTest, SelectedRuleDoesNotDecayUnderTheSelectedReading) {
  RuleLearner learner(3, params());
  for (int n = 0; n < 50; ++n) EXPECT_EQ(learner.cycle({false, true, true}), 1);
  EXPECT_EQ(learner.weights()[1], 500.0);  // fired every cycle: exactly 500
  // triggered but not selected: it did not fire, so it decays
  EXPECT_NEAR(learner.weights()[2], 500.0 * std::pow(0.997, 50), 1e-9);
  EXPECT_NEAR(learner.weights()[0], 500.0 * std::pow(0.997, 50), 1e-9);
}

TEST(RuleLearningTest, TriggeredReadingSparesEveryTriggeredRule) {
  RuleLearner learner(3, params(150, 0.003, FireReading::kTriggered));
  for (int n = 0; n < 50; ++n) learner.cycle({true, true, false});
  EXPECT_EQ(learner.weights()[0], 500.0);
  EXPECT_EQ(learner.weights()[1], 500.0);
  EXPECT_NEAR(learner.weights()[2], 500.0 * std::pow(0.997, 50), 1e-9);
}

TEST(RuleLearningTest, TouchAddsCToTheSelectedRule) {
  for (double C : {150.0, 120.0, 90.0}) {
    RuleLearner learner(3, params(C));
    learner.cycle({false, true, false});
    learner.on_touch();
    EXPECT_EQ(learner.weights()[1], 500.0 + C);
    EXPECT_EQ(learner.weights()[0], 500.0 * 0.997);
    learner.on_touch();  // every touch counts
    EXPECT_EQ(learner.weights()[1], 500.0 + 2 * C);
  }
}

TEST(RuleLearningTest, DecayThenTouchArithmetic) {
  RuleLearner learner(2, params(120));
  learner.cycle({true, false});   // rule 0 selected: 500, rule 1: 500 * 0.997
  learner.cycle({false, true});   // rule 1 selected (498.5 is the only triggered)
  learner.on_touch();             // rule 1: 498.5 + 120
  learner.cycle({false, false});  // both decay
  EXPECT_DOUBLE_EQ(learner.weights()[0], 500.0 * 0.997 * 0.997);
  EXPECT_DOUBLE_EQ(learner.weights()[1], (500.0 * 0.997 + 120.0) * 0.997);
}

TEST(RuleLearningTest, GoalAddsBToTheRuleSelectedAtTheScoringTouch) {
  RuleLearner learner(2, params());
  learner.cycle({true, false});
  learner.on_touch();            // rule 0 kicked the ball ...
  learner.cycle({false, true});  // ... then rule 1 took over before the goal
  learner.on_goal();
  EXPECT_EQ(learner.credited(), 0);
  EXPECT_DOUBLE_EQ(learner.weights()[0], (500.0 + 150.0) * 0.997 + 3000.0);
  EXPECT_DOUBLE_EQ(learner.weights()[1], 500.0 * 0.997);
}

TEST(RuleLearningTest, GoalWithoutATouchCreditsTheSelectedRule) {
  RuleLearner learner(2, params());
  learner.cycle({false, true});
  learner.on_goal();
  EXPECT_EQ(learner.weights()[1], 3500.0);
}

TEST(RuleLearningTest, EventsWithNoRuleSelectedChangeNothing) {
  RuleLearner learner(2, params());
  learner.cycle({false, false});
  learner.on_touch();
  learner.on_goal();
  EXPECT_EQ(learner.weights()[0], 500.0 * 0.997);
  EXPECT_EQ(learner.weights()[1], 500.0 * 0.997);
}

TEST(RuleSelectionTest, HighestTriggeredWeightWinsTiesGoToTheEarlierRule) {
  const std::vector<double> w = {500, 700, 700, 900};
  EXPECT_EQ(select_rule(w, {true, true, true, false}),
            1);  // 900 is not triggered; 700 tie -> earlier
  EXPECT_EQ(select_rule(w, {true, false, true, false}), 2);
  EXPECT_EQ(select_rule(w, {true, false, false, false}), 0);
  EXPECT_EQ(select_rule(w, {true, true, true, true}), 3);
  EXPECT_EQ(select_rule(w, {false, false, false, false}), -1);
  const std::vector<double> equal(4, 500);
  EXPECT_EQ(select_rule(equal, {false, true, true, true}), 1);  // before learning: file order
}

TEST(RuleSelectionTest, AProportionalDrawPicksEachTriggeredRuleInShareOfItsWeight) {
  const std::vector<double> w = {100, 300, 600, 1000};
  const std::vector<bool> t = {true, true, true, false};  // 1000 is not triggered
  // the triggered weights cut [0, 1) at 0.1 and 0.4
  EXPECT_EQ(draw_rule(w, t, 0.0), 0);
  EXPECT_EQ(draw_rule(w, t, 0.0999), 0);
  EXPECT_EQ(draw_rule(w, t, 0.1001), 1);
  EXPECT_EQ(draw_rule(w, t, 0.3999), 1);
  EXPECT_EQ(draw_rule(w, t, 0.4001), 2);
  EXPECT_EQ(draw_rule(w, t, 0.9999999), 2);
  EXPECT_EQ(draw_rule(w, {false, false, false, false}, 0.5), -1);
  // over many seeded draws the shares follow the weights
  Rng rng(7);
  std::vector<int> count(4, 0);
  const int n = 100000;
  for (int i = 0; i < n; ++i) ++count[draw_rule(w, t, rng.uniform())];
  EXPECT_NEAR(count[0] / double(n), 0.1, 0.005);
  EXPECT_NEAR(count[1] / double(n), 0.3, 0.005);
  EXPECT_NEAR(count[2] / double(n), 0.6, 0.005);
  EXPECT_EQ(count[3], 0);
}

TEST(RuleLearningTest, AProportionalLearnerDrawsWhenTheSituationChangesAndIsSeeded) {
  LearningParams p = params();
  p.selection = SelectionPolicy::kProportional;
  p.seed = 42;
  const std::vector<bool> a = {true, true, true, false}, b = {true, false, true, true};
  auto run = [&](uint64_t seed) {
    p.seed = seed;
    RuleLearner learner(4, p);
    std::vector<int> picks;
    int changes_within_a_situation = 0;
    for (int situation = 0; situation < 200; ++situation) {
      const std::vector<bool>& t = situation % 2 ? b : a;
      const int first = learner.cycle(t);
      EXPECT_TRUE(first >= 0 && t[first]);
      for (int k = 0; k < 4; ++k) changes_within_a_situation += learner.cycle(t) != first;
      picks.push_back(first);
    }
    EXPECT_EQ(changes_within_a_situation, 0);  // the same situation keeps its rule
    return picks;
  };
  const std::vector<int> one = run(42), again = run(42), other = run(43);
  EXPECT_EQ(one, again);  // one seed, one sequence of draws
  EXPECT_NE(one, other);
  // every triggered rule is drawn sometimes: the draws spread over the conflict set
  std::vector<int> seen(4, 0);
  for (int r : one) ++seen[r];
  for (int r = 0; r < 4; ++r) EXPECT_GT(seen[r], 0) << "rule " << r;
}

TEST(RuleLearningTest, UnderTheProportionalPolicyCChangesTheDraws) {
  // the same situations and touches at two values of C: the rewarded rule takes a larger
  // share of the draws at the larger C (under the highest weight C changes no selection)
  auto share_of_rewarded = [](double C) {
    LearningParams p = params(C, 0.0);  // no decay: only the touches move the weights
    p.selection = SelectionPolicy::kProportional;
    p.seed = 5;
    RuleLearner learner(2, p);
    const std::vector<bool> both = {true, true}, none = {false, false};
    int zero = 0, draws = 0;
    for (int i = 0; i < 400; ++i) {
      learner.cycle(none);  // a change of situation between draws
      const int s = learner.cycle(both);
      ++draws;
      zero += s == 0;
      if (s == 0 && i % 10 == 0) learner.on_touch();  // rule 0 earns the touches
    }
    return zero / double(draws);
  };
  const double low = share_of_rewarded(30), high = share_of_rewarded(300);
  EXPECT_GT(low, 0.5);
  EXPECT_GT(high, low + 0.05) << "C 30: " << low << ", C 300: " << high;
}

TEST(RuleLearningTest, ParamsComeFromTheMatchAndTheRules) {
  config::LearningConfig match;
  match.C = 90;
  match.B = 2500;
  match.epsilon = 0.01;
  RuleSet rules;
  rules.initial_weight = 400;
  rules.fire = FireReading::kTriggered;
  rules.selection = SelectionPolicy::kProportional;
  const LearningParams p = LearningParams::from(match, rules);
  EXPECT_EQ(p.C, 90);
  EXPECT_EQ(p.B, 2500);
  EXPECT_EQ(p.epsilon, 0.01);
  EXPECT_EQ(p.initial_weight, 400);
  EXPECT_EQ(p.fire, FireReading::kTriggered);
  EXPECT_EQ(p.selection, SelectionPolicy::kProportional);
  LearningParams bad = p;
  bad.epsilon = 1.5;
  try {
    bad.validate();
    FAIL() << "epsilon 1.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "LearningParams.epsilon = 1.5: must lie in [0, 1)");
  }
}

class WeightsFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rules_.file = "deploy/rules/test.yaml";
    for (const char* n : {"alpha", "beta", "gamma"})
      rules_.rules.push_back(Rule{n, Condition{}, Role::kKicker, 0});
  }
  std::string write(const std::string& text) { return dir_.write("w.yaml", text); }
  testing::TempDir dir_;
  RuleSet rules_;
};

TEST_F(WeightsFileTest, SaveLoadRoundTripIsExact) {
  RuleLearner learner(3, params());
  for (int i = 0; i < 77; ++i) learner.cycle({i % 3 == 0, true, false});
  learner.on_touch();
  const std::string path = (dir_.path() / "nested" / "red_2.yaml").string();
  save_weights(path, rules_, learner.weights(), "red/2", 4);
  const LearnedWeights back = load_weights(path, rules_);
  EXPECT_EQ(back.matches, 4);
  ASSERT_EQ(back.weights.size(), 3u);
  for (size_t i = 0; i < 3; ++i)
    EXPECT_EQ(back.weights[i], learner.weights()[i]) << i;  // bit for bit
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST_F(WeightsFileTest, RuleMissingFromTheFileKeepsTheInitialWeight) {
  const LearnedWeights w = load_weights(write("matches: 1\nweights:\n  beta: 812.5\n"), rules_);
  EXPECT_EQ(w.weights, (std::vector<double>{500, 812.5, 500}));
}

TEST_F(WeightsFileTest, UnknownRuleBadWeightAndUnknownKeyAreErrorsWithLineAndKey) {
  const auto message = [&](const std::string& text) {
    try {
      load_weights(write(text), rules_);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("weights:\n  alpha: 1\n  delta: 2\n").find("w.yaml:3: key 'weights.delta'"),
            std::string::npos)
      << message("weights:\n  alpha: 1\n  delta: 2\n");
  EXPECT_NE(
      message("weights:\n  alpha: 1\n  delta: 2\n").find("is not a rule of deploy/rules/test.yaml"),
      std::string::npos);
  EXPECT_NE(message("weights:\n  gamma: -3\n")
                .find("w.yaml:2: key 'weights.gamma' = '-3': must be a weight > 0"),
            std::string::npos)
      << message("weights:\n  gamma: -3\n");
  EXPECT_NE(message("weights:\n  gamma: lots\n").find("must be a number"), std::string::npos);
  EXPECT_NE(message("wieghts: {}\n").find("unknown key 'wieghts'"), std::string::npos);
}

}  // namespace
}  // namespace qs::strategy
