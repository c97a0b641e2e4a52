#include "sim/referee/ball_stuck_rule.hpp"

#include <gtest/gtest.h>

namespace qs::referee {
namespace {

TEST(BallStuckRule, ResetAfterExactlyTheConfiguredTimeUntouched) {
  BallStuckRule rule(15.0);
  rule.restart(2.0);
  int tick = 200;  // 100 Hz ticks from 2.00 s
  for (; tick < 1700; ++tick) ASSERT_FALSE(rule.update(0.01 * tick)) << tick;
  EXPECT_TRUE(rule.update(0.01 * tick));  // 17.00 s: 15 s untouched
  // restarted by the reset: the next one 15 s later
  EXPECT_FALSE(rule.update(0.01 * (tick + 1)));
  EXPECT_NEAR(rule.untouched_for(0.01 * (tick + 1)), 0.01, 1e-9);
  EXPECT_FALSE(rule.update(31.99));
  EXPECT_TRUE(rule.update(32.0));
}

TEST(BallStuckRule, TouchRestartsTheTime) {
  BallStuckRule rule(15.0);
  rule.restart(0.0);
  EXPECT_FALSE(rule.update(14.0));
  rule.touched(14.0);
  EXPECT_FALSE(rule.update(28.99));
  EXPECT_TRUE(rule.update(29.0));
}

TEST(BallStuckRule, ZeroIsOff) {
  BallStuckRule rule(0.0);
  rule.restart(0.0);
  EXPECT_FALSE(rule.update(1e6));
}

TEST(FreeBallSpot, CentreWhenFree) {
  const auto spot = free_ball_spot({{0.5, 0.0}, {-0.3, 0.2}}, 0.15, 2.8, 1.8, 0.15);
  EXPECT_EQ(spot, Eigen::Vector2d::Zero());
}

TEST(FreeBallSpot, NearestFreeSpotWhenTheCentreIsTaken) {
  // a robot on the centre spot: the first free spot is on the ring just outside its
  // clearance, searched counter-clockwise from +x
  const auto spot = free_ball_spot({{0.0, 0.0}}, 0.15, 2.8, 1.8, 0.15);
  EXPECT_NEAR(spot.norm(), 0.15, 1e-9);
  EXPECT_NEAR(spot.x(), 0.15, 1e-9);
  // robots around the centre push it further; the spot is clear of all of them
  const std::vector<Eigen::Vector2d> robots = {
      {0.0, 0.0}, {0.2, 0.0}, {0.0, 0.2}, {-0.2, 0.0}, {0.0, -0.2}};
  const auto far = free_ball_spot(robots, 0.15, 2.8, 1.8, 0.15);
  for (const auto& r : robots) EXPECT_GE((far - r).norm(), 0.15 - 1e-9);
  EXPECT_LT(far.norm(), 0.5);
}

TEST(FreeBallSpot, CentreWhenNothingIsFree) {
  std::vector<Eigen::Vector2d> robots;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) robots.push_back({0.1 * i, 0.1 * j});
  EXPECT_EQ(free_ball_spot(robots, 0.15, 1.0, 1.0, 0.1), Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace qs::referee
