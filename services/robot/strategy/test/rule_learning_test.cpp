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

TEST(RuleLearningTest, ParamsComeFromTheMatchAndTheRules) {
  config::LearningConfig match;
  match.C = 90;
  match.B = 2500;
  match.epsilon = 0.01;
  RuleSet rules;
  rules.initial_weight = 400;
  rules.fire = FireReading::kTriggered;
  const LearningParams p = LearningParams::from(match, rules);
  EXPECT_EQ(p.C, 90);
  EXPECT_EQ(p.B, 2500);
  EXPECT_EQ(p.epsilon, 0.01);
  EXPECT_EQ(p.initial_weight, 400);
  EXPECT_EQ(p.fire, FireReading::kTriggered);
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
