#include "sim/referee/ball_touch_rule.hpp"

#include <gtest/gtest.h>

namespace qs::referee {
namespace {

const RobotKey kRed2{Team::kRed, 2};
const RobotKey kBlue1{Team::kBlue, 1};

TEST(BallTouchRule, OneEventPerTouchEpisode) {
  BallTouchRule rule(0.2);
  // a robot dribbles: contact on most ticks from 1.00 s to 1.50 s, gaps shorter than 0.2 s
  int events = 0;
  for (int i = 100; i <= 150; ++i) {
    const bool contact = i % 7 != 0 && (i < 120 || i > 135);  // longest gap 1.19 -> 1.36 s
    events += static_cast<int>(
        rule.update(0.01 * i, contact ? std::vector{kRed2} : std::vector<RobotKey>{}).size());
  }
  EXPECT_EQ(events, 1);
}

TEST(BallTouchRule, NewEpisodeAfterDebounceWithoutContact) {
  BallTouchRule rule(0.2);
  EXPECT_EQ(rule.update(1.00, {kRed2}), std::vector{kRed2});
  EXPECT_TRUE(rule.update(1.19, {kRed2}).empty());            // 0.19 s since the last contact
  EXPECT_TRUE(rule.update(1.38, {kRed2}).empty());            // 0.19 s again: the episode goes on
  EXPECT_EQ(rule.update(1.58, {kRed2}), std::vector{kRed2});  // exactly 0.2 s: a new one
}

TEST(BallTouchRule, RobotsDebouncedIndependently) {
  BallTouchRule rule(0.2);
  EXPECT_EQ(rule.update(1.0, {kRed2}), std::vector{kRed2});
  EXPECT_EQ(rule.update(1.01, {kBlue1, kRed2}), std::vector{kBlue1});
  EXPECT_EQ(rule.last_toucher(), kBlue1);  // the first listed wins a shared tick
  EXPECT_EQ(rule.last_touch_time(), 1.01);
  EXPECT_TRUE(rule.update(1.02, {kRed2}).empty());
  EXPECT_EQ(rule.last_toucher(), kRed2);
}

TEST(BallTouchRule, TouchSensorFlagIsTakenOnce) {
  BallTouchRule rule(0.2);
  EXPECT_FALSE(rule.take_touched(kRed2));
  rule.update(1.0, {kRed2});
  rule.update(1.01, {kRed2});  // within the episode: still sets the sensor
  EXPECT_TRUE(rule.take_touched(kRed2));
  EXPECT_FALSE(rule.take_touched(kRed2));
  EXPECT_FALSE(rule.take_touched(kBlue1));
  rule.update(1.02, {kRed2});
  EXPECT_TRUE(rule.take_touched(kRed2));
}

TEST(BallTouchRule, KickoffResetForgetsTheLastToucher) {
  BallTouchRule rule(0.2);
  EXPECT_EQ(rule.last_toucher(), std::nullopt);
  rule.update(3.0, {kBlue1});
  EXPECT_EQ(rule.last_toucher(), kBlue1);
  rule.forget_last_toucher();
  EXPECT_EQ(rule.last_toucher(), std::nullopt);
  rule.update(3.01, {});
  EXPECT_EQ(rule.last_toucher(), std::nullopt);
}

}  // namespace
}  // namespace qs::referee
