#include "sim/referee/match_clock.hpp"

#include <gtest/gtest.h>

namespace qs::referee {
namespace {

TEST(MatchClock, CountsOnlyWhileRunning) {
  MatchClock clock(600.0, 2);
  EXPECT_EQ(clock.match_time(50.0), 0.0);
  clock.run(10.0);
  EXPECT_DOUBLE_EQ(clock.match_time(40.0), 30.0);
  clock.stop(40.0);
  EXPECT_DOUBLE_EQ(clock.match_time(100.0), 30.0);  // a kick-off pause
  clock.run(100.0);
  clock.run(120.0);  // already running: no effect
  EXPECT_DOUBLE_EQ(clock.match_time(150.0), 80.0);
}

TEST(MatchClock, HalvesAndEnd) {
  MatchClock clock(600.0, 2);
  EXPECT_DOUBLE_EQ(clock.half_length(), 300.0);
  clock.run(2.0);
  EXPECT_FALSE(clock.half_over(301.99));
  EXPECT_TRUE(clock.half_over(302.0));
  EXPECT_DOUBLE_EQ(clock.match_time(302.5), 300.0);  // clamped at the half's end
  EXPECT_FALSE(clock.end_half());
  EXPECT_FALSE(clock.running());
  EXPECT_EQ(clock.half(), 1);
  EXPECT_DOUBLE_EQ(clock.match_time(400.0), 300.0);  // half-time
  clock.next_half();
  EXPECT_EQ(clock.half(), 2);
  clock.run(412.0);
  EXPECT_FALSE(clock.half_over(711.99));
  EXPECT_TRUE(clock.half_over(712.0));
  EXPECT_TRUE(clock.end_half());
  EXPECT_DOUBLE_EQ(clock.match_time(800.0), 600.0);
}

TEST(MatchClock, OneHalfAndThreeHalves) {
  MatchClock one(90.0, 1);
  one.run(0.0);
  EXPECT_TRUE(one.half_over(90.0));
  EXPECT_TRUE(one.end_half());
  MatchClock three(90.0, 3);
  three.run(0.0);
  EXPECT_TRUE(three.half_over(30.0));
  EXPECT_FALSE(three.end_half());
  three.next_half();
  three.run(40.0);
  EXPECT_DOUBLE_EQ(three.half_end(), 60.0);
  EXPECT_TRUE(three.half_over(70.0));
  EXPECT_FALSE(three.end_half());
  three.next_half();
  EXPECT_EQ(three.half(), 3);
  three.run(80.0);
  EXPECT_TRUE(three.half_over(110.0));
  EXPECT_TRUE(three.end_half());
}

}  // namespace
}  // namespace qs::referee
