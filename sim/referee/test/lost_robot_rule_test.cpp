#include "sim/referee/lost_robot_rule.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace qs::referee {
namespace {

const RobotKey kRed1{Team::kRed, 1};
const RobotKey kRed2{Team::kRed, 2};
const RobotKey kBlue1{Team::kBlue, 1};

TEST(LostRobotRule, FirstObservationJoinsLiveRobotsAndLosesSilentOnes) {
  LostRobotRule rule(2.0);
  const auto u = rule.update({{kRed1, 0.0}, {kRed2, 0.5}, {kBlue1, 3.0}});
  EXPECT_EQ(u.joined, (std::vector{kRed1, kRed2}));
  EXPECT_EQ(u.lost, std::vector{kBlue1});
  EXPECT_EQ(rule.robots_known(), 3);
  EXPECT_EQ(rule.robots_alive(), 2);
  EXPECT_TRUE(rule.is_lost(kBlue1));
  EXPECT_FALSE(rule.is_lost(kRed1));
  EXPECT_FALSE(rule.is_lost({Team::kBlue, 9}));  // never observed
}

TEST(LostRobotRule, LostAfterTheConfiguredSilenceAndRejoins) {
  LostRobotRule rule(2.0);
  rule.update({{kRed1, 0.0}, {kRed2, 0.0}});
  // red/2's process dies at 1.00 s: its command age grows by 0.01 s a tick
  for (int i = 1; i < 200; ++i) {
    const auto u = rule.update({{kRed1, 0.0}, {kRed2, 0.01 * i}});
    ASSERT_TRUE(u.lost.empty()) << i;
  }
  auto u = rule.update({{kRed1, 0.0}, {kRed2, 2.0}});
  EXPECT_EQ(u.lost, std::vector{kRed2});
  EXPECT_TRUE(u.joined.empty());
  EXPECT_EQ(rule.robots_alive(), 1);
  // reported once, not every tick while silent
  EXPECT_TRUE(rule.update({{kRed1, 0.0}, {kRed2, 2.01}}).lost.empty());
  EXPECT_TRUE(rule.update({{kRed1, 0.0}, {kRed2, 60.0}}).lost.empty());
  // restarted, it sends again
  u = rule.update({{kRed1, 0.0}, {kRed2, 0.0}});
  EXPECT_EQ(u.joined, std::vector{kRed2});
  EXPECT_TRUE(u.lost.empty());
  EXPECT_EQ(rule.robots_alive(), 2);
  EXPECT_TRUE(rule.update({{kRed1, 0.0}, {kRed2, 0.01}}).joined.empty());
}

TEST(LostRobotRule, MissingRobotsKeepTheirStateAndNanIsSilent) {
  LostRobotRule rule(2.0);
  rule.update({{kRed1, 0.0}, {kBlue1, 0.0}});
  EXPECT_TRUE(rule.update({{kRed1, 0.0}}).lost.empty());
  EXPECT_FALSE(rule.is_lost(kBlue1));
  EXPECT_EQ(rule.update({{kBlue1, std::numeric_limits<double>::quiet_NaN()}}).lost,
            std::vector{kBlue1});
}

}  // namespace
}  // namespace qs::referee
