#include "sim/referee/goal_rule.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/model/field_model.hpp"

namespace qs::referee {
namespace {

// default field: goal lines at x = +-1.4 m, mouth 0.6 m (posts at y = +-0.3), ball r 0.04 m
constexpr double kLine = 1.4;
constexpr double kRadius = 0.04;

Eigen::Vector3d ball(double x, double y) { return {x, y, kRadius}; }

GoalRule armed_rule() {
  GoalRule rule(model::default_field_model());
  rule.arm();
  return rule;
}

TEST(GoalRule, BallWhollyInBlueGoalIsRedGoalAndYellowIsBlue) {
  const GoalRule rule(model::default_field_model());
  EXPECT_EQ(rule.goal_at(ball(kLine + kRadius + 1e-6, 0.0)), Team::kRed);
  EXPECT_EQ(rule.goal_at(ball(-kLine - kRadius - 1e-6, 0.1)), Team::kBlue);
  EXPECT_EQ(rule.goal_at(ball(kLine + 0.15, -0.29)), Team::kRed);
  EXPECT_EQ(rule.goal_at(ball(0.0, 0.0)), std::nullopt);
}

TEST(GoalRule, BallOnOrTouchingTheLineIsNoGoal) {
  const GoalRule rule(model::default_field_model());
  EXPECT_EQ(rule.goal_at(ball(kLine, 0.0)), std::nullopt);            // centre on the line
  EXPECT_EQ(rule.goal_at(ball(kLine + kRadius, 0.0)), std::nullopt);  // near side on the line
  EXPECT_EQ(rule.goal_at(ball(-kLine - kRadius, 0.0)), std::nullopt);
}

TEST(GoalRule, CountedOncePerCrossingAndReArmedOnlyByTheKickoffReset) {
  GoalRule rule = armed_rule();
  // the ball rolls in and rests in the goal for many ticks
  int goals = 0;
  for (int i = 0; i <= 200; ++i) {
    const double x = std::min(kLine + 0.15, 1.0 + 0.005 * i);
    if (rule.update(ball(x, 0.05))) ++goals;
  }
  EXPECT_EQ(goals, 1);
  EXPECT_FALSE(rule.armed());
  // it bounces out and back in: still the same crossing until the reset
  EXPECT_EQ(rule.update(ball(kLine - 0.1, 0.0)), std::nullopt);
  EXPECT_EQ(rule.update(ball(kLine + 0.1, 0.0)), std::nullopt);
  // after the kick-off reset the next crossing counts
  rule.arm();
  EXPECT_EQ(rule.update(ball(0.0, 0.0)), std::nullopt);
  EXPECT_EQ(rule.update(ball(-kLine - 0.1, 0.0)), Team::kBlue);
}

TEST(GoalRule, StartsDisarmed) {
  GoalRule rule(model::default_field_model());
  EXPECT_FALSE(rule.armed());
  EXPECT_EQ(rule.update(ball(kLine + 0.1, 0.0)), std::nullopt);
}

TEST(GoalRule, BallBouncingOffThePostIsNoGoal) {
  GoalRule rule = armed_rule();
  // the ball comes in diagonally, hits the post at (1.4, 0.3) and goes back: its centre
  // gets at most one radius from the post, never wholly behind the line
  const Eigen::Vector2d post(kLine, 0.3);
  const Eigen::Vector2d in(-0.6, -0.8);  // unit vector of the incoming path, reversed
  for (int i = 100; i >= 0; --i) {
    const Eigen::Vector2d c = post + in * (kRadius + 0.002 * i);
    EXPECT_EQ(rule.update(ball(c.x(), c.y())), std::nullopt) << i;
  }
  for (int i = 0; i <= 100; ++i) {
    const Eigen::Vector2d c = post + Eigen::Vector2d(-0.6, 0.8) * (kRadius + 0.002 * i);
    EXPECT_EQ(rule.update(ball(c.x(), c.y())), std::nullopt) << i;
  }
  // and a ball pressed into the post's corner from inside the mouth half-way over the line
  EXPECT_EQ(rule.update(ball(kLine + 0.5 * kRadius, 0.3 - kRadius)), std::nullopt);
  EXPECT_TRUE(rule.armed());
}

TEST(GoalRule, BallRollingAlongTheLineIsNoGoal) {
  GoalRule rule = armed_rule();
  for (int i = 0; i <= 160; ++i) {
    const double y = -0.8 + 0.01 * i;
    EXPECT_EQ(rule.update(ball(kLine, y)), std::nullopt) << y;
    EXPECT_EQ(rule.update(ball(kLine + kRadius, y)), std::nullopt) << y;
    EXPECT_EQ(rule.update(ball(-kLine - kRadius, y)), std::nullopt) << y;
  }
  EXPECT_TRUE(rule.armed());
}

TEST(GoalRule, BallBehindTheLineOutsideTheMouthIsNoGoal) {
  GoalRule rule = armed_rule();
  EXPECT_EQ(rule.update(ball(kLine + 0.1, 0.31)), std::nullopt);
  EXPECT_EQ(rule.update(ball(kLine + 0.1, -0.5)), std::nullopt);
  EXPECT_EQ(rule.update(ball(-kLine - 0.1, 0.3)), std::nullopt);  // exactly at the post
  EXPECT_EQ(rule.update(ball(-kLine - 0.1, -0.85)), std::nullopt);
  EXPECT_TRUE(rule.armed());
  // just inside the post counts (the goal box is as wide as the mouth)
  EXPECT_EQ(rule.update(ball(-kLine - 0.1, -0.29)), Team::kBlue);
}

TEST(GoalRule, NonFiniteBallIsNoGoal) {
  GoalRule rule = armed_rule();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rule.update(ball(nan, 0.0)), std::nullopt);
  EXPECT_EQ(rule.update(ball(kLine + 0.1, nan)), std::nullopt);
  EXPECT_TRUE(rule.armed());
}

}  // namespace
}  // namespace qs::referee
