#include "sim/referee/fallen_robot_rule.hpp"

#include <gtest/gtest.h>

#include "common/config/referee_config.hpp"

namespace qs::referee {
namespace {

const RobotKey kRed1{Team::kRed, 1};
const RobotKey kBlue3{Team::kBlue, 3};

TEST(FallenRobotRule, OffByDefaultRobotsMustGetUpThemselves) {
  FallenRobotRule rule(config::RefereeConfig{}.fallen_reset_s);
  auto first = rule.update(1.0, {{kRed1, true}});
  EXPECT_EQ(first.fell, std::vector{kRed1});
  for (int i = 1; i <= 10000; ++i) {
    const auto u = rule.update(1.0 + 0.01 * i, {{kRed1, true}});
    ASSERT_TRUE(u.fell.empty());
    ASSERT_TRUE(u.reset.empty());
  }
  EXPECT_TRUE(rule.is_fallen(kRed1));
  // it gets up by itself, falls again: a new event
  EXPECT_TRUE(rule.update(200.0, {{kRed1, false}}).fell.empty());
  EXPECT_FALSE(rule.is_fallen(kRed1));
  EXPECT_EQ(rule.update(200.01, {{kRed1, true}}).fell, std::vector{kRed1});
}

TEST(FallenRobotRule, ResetAfterTheConfiguredTimeWhenOn) {
  FallenRobotRule rule(5.0);
  EXPECT_EQ(rule.update(10.0, {{kRed1, false}, {kBlue3, true}}).fell, std::vector{kBlue3});
  for (int i = 1; i < 500; ++i)
    ASSERT_TRUE(rule.update(10.0 + 0.01 * i, {{kRed1, false}, {kBlue3, true}}).reset.empty()) << i;
  const auto u = rule.update(15.0, {{kRed1, false}, {kBlue3, true}});
  ASSERT_EQ(u.reset.size(), 1u);
  EXPECT_EQ(u.reset[0].robot, kBlue3);
  EXPECT_NEAR(u.reset[0].lay_s, 5.0, 1e-9);
  EXPECT_TRUE(u.fell.empty());
  // the reset ended that fall; still lying on the next tick is a new fall
  EXPECT_FALSE(rule.is_fallen(kBlue3));
  EXPECT_EQ(rule.update(15.01, {{kBlue3, true}}).fell, std::vector{kBlue3});
}

TEST(FallenRobotRule, GettingUpBeforeTheLimitCancelsTheReset) {
  FallenRobotRule rule(5.0);
  rule.update(0.0, {{kRed1, true}});
  rule.update(4.9, {{kRed1, false}});
  EXPECT_EQ(rule.update(5.0, {{kRed1, true}}).fell, std::vector{kRed1});
  EXPECT_TRUE(rule.update(9.99, {{kRed1, true}}).reset.empty());
  EXPECT_EQ(rule.update(10.0, {{kRed1, true}}).reset.size(), 1u);
}

TEST(FallenRobotRule, ForgetEndsAFall) {
  FallenRobotRule rule(5.0);
  rule.update(0.0, {{kRed1, true}});
  rule.forget(kRed1);  // placed standing at a kick-off
  EXPECT_EQ(rule.update(3.0, {{kRed1, true}}).fell, std::vector{kRed1});
  EXPECT_TRUE(rule.update(7.99, {{kRed1, true}}).reset.empty());
  EXPECT_EQ(rule.update(8.0, {{kRed1, true}}).reset.size(), 1u);
}

}  // namespace
}  // namespace qs::referee
