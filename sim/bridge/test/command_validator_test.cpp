#include "sim/bridge/command_validator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "common/dds/convert.hpp"

using namespace qs;
using namespace qs::sim;

namespace {
const RobotKey kRed2{Team::kRed, 2};

qs_msg_JointCommand stand_command(uint32_t tick) {
  qs_msg_JointCommand c;
  std::memset(&c, 0, sizeof c);
  c.robot = dds::to_msg(kRed2);
  c.tick = tick;
  return c;
}
}  // namespace

TEST(CommandValidator, AcceptsWithinLimits) {
  model::RobotModel m;
  CommandValidator v(m, kRed2);
  ServoTargets t;
  auto c = stand_command(1);
  c.leg_target[4] = 0.3f;
  EXPECT_EQ(v.check(c, t), Verdict::kAccepted);
  EXPECT_FLOAT_EQ(t.leg[4], 0.3f);
  EXPECT_EQ(v.counters().accepted, 1u);
}

TEST(CommandValidator, RejectsNonFiniteAndKeepsPreviousTargets) {
  model::RobotModel m;
  CommandValidator v(m, kRed2);
  ServoTargets t;
  auto c = stand_command(1);
  c.leg_target[0] = 0.5f;
  ASSERT_EQ(v.check(c, t), Verdict::kAccepted);
  auto bad = stand_command(2);
  bad.leg_target[7] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(v.check(bad, t), Verdict::kNonFinite);
  bad = stand_command(3);
  bad.head_tilt = std::numeric_limits<float>::infinity();
  EXPECT_EQ(v.check(bad, t), Verdict::kNonFinite);
  EXPECT_FLOAT_EQ(t.leg[0], 0.5f);
  EXPECT_TRUE(std::isfinite(t.leg[7]));
  EXPECT_EQ(v.counters().non_finite, 2u);
}

TEST(CommandValidator, ClampsBeyondLimits) {
  model::RobotModel m;
  CommandValidator v(m, kRed2);
  ServoTargets t;
  auto c = stand_command(1);
  c.leg_target[2] = 100.f;  // knee
  c.head_pan = -100.f;
  EXPECT_EQ(v.check(c, t), Verdict::kClamped);
  EXPECT_FLOAT_EQ(t.leg[2], static_cast<float>(m.leg_limits[2].upper));
  EXPECT_FLOAT_EQ(t.head_pan, static_cast<float>(m.head_pan.lower));
  EXPECT_EQ(v.counters().clamped, 1u);
}

TEST(CommandValidator, RejectsPastTicksAndForeignRobots) {
  model::RobotModel m;
  CommandValidator v(m, kRed2);
  ServoTargets t;
  ASSERT_EQ(v.check(stand_command(10), t), Verdict::kAccepted);
  EXPECT_EQ(v.check(stand_command(10), t), Verdict::kStale);
  EXPECT_EQ(v.check(stand_command(9), t), Verdict::kStale);
  auto foreign = stand_command(11);
  foreign.robot = dds::to_msg(RobotKey{Team::kBlue, 2});
  EXPECT_EQ(v.check(foreign, t), Verdict::kWrongRobot);
  EXPECT_EQ(v.check(stand_command(11), t), Verdict::kAccepted);
  EXPECT_EQ(v.counters().stale, 2u);
  EXPECT_EQ(v.counters().wrong_robot, 1u);
}

// One command with a far-future tick must not make every genuine command after it stale.
TEST(CommandValidator, AcceptsOnlyTheTicksTheSimulatorSentWithinItsWindow) {
  model::RobotModel m;
  CommandValidator v(m, kRed2);
  ServoTargets t;
  v.expect(100, 0);
  EXPECT_EQ(v.check(stand_command(1000000), t), Verdict::kFuture);
  EXPECT_EQ(v.check(stand_command(99), t), Verdict::kStale);
  EXPECT_EQ(v.check(stand_command(100), t), Verdict::kAccepted);
  v.expect(101, 0);
  EXPECT_EQ(v.check(stand_command(101), t), Verdict::kAccepted);
  v.expect(130, 25);  // real time: a lag of up to 25 ticks
  EXPECT_EQ(v.check(stand_command(104), t), Verdict::kStale);
  EXPECT_EQ(v.check(stand_command(105), t), Verdict::kAccepted);
  EXPECT_EQ(v.check(stand_command(131), t), Verdict::kFuture);
  EXPECT_EQ(v.counters().future, 2u);
  EXPECT_EQ(v.counters().stale, 2u);
  EXPECT_EQ(v.counters().accepted, 3u);
}
