#include "sim/referee/ball_stuck_rule.hpp"

#include <gtest/gtest.h>

#include <limits>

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

// the default field's neutral spots: the centre, then (+-0.7, +-0.45)
const std::vector<Eigen::Vector2d> kSpots = {
    {0, 0}, {0.7, 0.45}, {0.7, -0.45}, {-0.7, 0.45}, {-0.7, -0.45}};

TEST(DropSpot, TheNeutralSpotNearestTheBall) {
  const std::vector<Eigen::Vector2d> robots = {{1.0, 0.5}, {-0.3, 0.2}};
  // a ball in blue's corner stays in blue's half, on its side of the long axis
  EXPECT_EQ(drop_spot({1.3, -0.8}, kSpots, robots, 0.15, 2.8, 1.8, 0.15),
            Eigen::Vector2d(0.7, -0.45));
  EXPECT_EQ(drop_spot({-1.2, 0.85}, kSpots, robots, 0.15, 2.8, 1.8, 0.15),
            Eigen::Vector2d(-0.7, 0.45));
  // near the halfway line the centre spot is nearest
  EXPECT_EQ(drop_spot({0.1, 0.3}, kSpots, robots, 0.15, 2.8, 1.8, 0.15), Eigen::Vector2d::Zero());
}

TEST(DropSpot, ATakenSpotPassesToTheNextNearest) {
  // a robot stands on the nearest spot: the next nearest free one
  const std::vector<Eigen::Vector2d> robots = {{0.72, -0.44}};
  EXPECT_EQ(drop_spot({1.3, -0.8}, kSpots, robots, 0.15, 2.8, 1.8, 0.15),
            Eigen::Vector2d(0.7, 0.45));
  // every spot taken: the free point nearest the centre, clear of every robot
  std::vector<Eigen::Vector2d> all = kSpots;
  const auto spot = drop_spot({1.3, -0.8}, kSpots, all, 0.15, 2.8, 1.8, 0.15);
  for (const auto& r : all) EXPECT_GE((spot - r).norm(), 0.15 - 1e-9);
  EXPECT_NEAR(spot.norm(), 0.15, 1e-9);
}

TEST(DropSpot, TheCentreOnlyAndABallLost) {
  const std::vector<Eigen::Vector2d> centre = {{0, 0}};
  EXPECT_EQ(drop_spot({1.3, -0.8}, centre, {}, 0.15, 2.8, 1.8, 0.15), Eigen::Vector2d::Zero());
  // a ball whose position is not finite counts as lying at the centre spot
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(drop_spot({nan, 0.3}, kSpots, {}, 0.15, 2.8, 1.8, 0.15), Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace qs::referee
