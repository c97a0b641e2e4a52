// The locomotion module on the articulated robot in ODE (the paper's crawl gait).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/model/robot_model.hpp"
#include "common/testing/test_domain.hpp"
#include "tests/gait/gait_trial.hpp"

using namespace qs;
using namespace qs::gait_trial;

namespace {
model::RobotModel robot() {
  return model::load_robot_model(test_support::source_dir() + "/deploy/robots/quadruped.yaml");
}
}  // namespace

// 20 s of the default crawl (6.7 cm/s commanded) covers at least 1.0 m in the 17 s after
// the warm-up, without a fall or a false fall detection.
TEST(WalkingInOde, WalksAtLeastOneMetreIn20SecondsWithoutFalling) {
  Options o;
  o.seconds = 20;
  const RunResult r = run_walk(o, robot(), 0);
  EXPECT_GE(r.distance, 1.0);
  EXPECT_EQ(r.falls, 0);
  EXPECT_EQ(r.false_detections, 0);
}

TEST(WalkingInOde, TurnsOnTheCommandedRadius) {
  Options o;
  o.gait = "turn-left";
  o.radius = 0.3;
  o.seconds = 20;
  const RunResult r = run_walk(o, robot(), 0);
  EXPECT_NEAR(r.radius, 0.3, 0.06);
  EXPECT_GT(r.rotation_rate, 0.0);
  EXPECT_EQ(r.falls, 0);
}

// The orbit: a rotation about a point 0.2 m ahead of G, as a robot goes round a ball in
// front. The trunk keeps to the circle about that point, the point stays put (a ball there
// would stay in front), and the robot stays up.
TEST(WalkingInOde, OrbitsAboutAPointAheadThatStaysPut) {
  for (const char* gait : {"orbit-ccw", "orbit-cw"}) {
    Options o;
    o.gait = gait;
    o.pivot = 0.2;
    o.seconds = 20;
    const RunResult r = run_walk(o, robot(), 0);
    EXPECT_NEAR(r.radius, 0.22, 0.03) << gait;
    EXPECT_LT(r.centre_drift, 0.01) << gait;
    EXPECT_GT(std::abs(r.rotation_rate), 0.15) << gait;
    EXPECT_EQ(r.rotation_rate > 0, std::string(gait) == "orbit-ccw") << gait;
    EXPECT_EQ(r.falls, 0) << gait;
  }
}

TEST(WalkingInOde, TransitionsNeverWaitMoreThanOneCycle) {
  Options o;
  o.gait = "turn-right";
  o.radius = 0.5;
  o.transitions = true;
  o.seconds = 30;
  const RunResult r = run_walk(o, robot(), 0);
  ASSERT_GE(r.switch_delays.size(), 4u);
  for (double d : r.switch_delays) EXPECT_LE(d, 1.0 + 1e-9);
  EXPECT_EQ(r.falls, 0);
}

TEST(WalkingInOde, FallDetectionFiresWhenPushedOverAndNotWhileWalking) {
  const PushOverResult pushed = run_push_over(robot(), 1.5);
  ASSERT_TRUE(pushed.physics_fell);
  EXPECT_TRUE(pushed.detected);
  EXPECT_LT(pushed.detection_delay, 1.5);
  const PushOverResult gentle = run_push_over(robot(), 0.0);
  EXPECT_FALSE(gentle.physics_fell);
  EXPECT_FALSE(gentle.detected);
}

TEST(WalkingInOde, StandsUpFromEitherSide) {
  for (const char* side : {"left", "right"}) {
    Options o;
    o.standup = side;
    const RunResult r = run_standup(o, robot(), 0);
    EXPECT_TRUE(r.stood_up) << side;
    EXPECT_LT(r.stand_time, 10.0) << side;
  }
}

// Standing on an end of the trunk (after a head-on collision or a rear-up) is stable: without
// a procedure for it a robot stays there for the rest of the half.
TEST(WalkingInOde, StandsUpFromEitherEndOfTheTrunk) {
  for (const char* end : {"front", "rear"}) {
    Options o;
    o.standup = end;
    const RunResult r = run_standup(o, robot(), 0);
    EXPECT_TRUE(r.stood_up) << end;
    EXPECT_LT(r.stand_time, 12.0) << end;
  }
}

// Four kicks from a standing approach (both paws, seeded ball placements in the kick zone):
// every kick plays, the ball goes along the body axis and the kicker stays upright.
// The 50-kick figures are in docs/gait.md (quadsoccer gait-test --gait kick --runs 50).
TEST(KickInOde, KicksTheBallAheadAndStaysUpright) {
  Options o;
  o.gait = "kick";
  std::vector<double> travel;
  for (int run = 0; run < 4; ++run) {
    const KickResult k = run_kick(o, robot(), run);
    EXPECT_TRUE(k.kicked) << "run " << run;
    EXPECT_FALSE(k.fell) << "run " << run;
    EXPECT_GT(k.travel, 0.08) << "run " << run;
    EXPECT_LT(k.direction_error, 10.0 * M_PI / 180) << "run " << run;
    EXPECT_LT(k.time_to_done, 2.5) << "run " << run;
    travel.push_back(k.travel);
  }
  std::sort(travel.begin(), travel.end());
  EXPECT_GT(0.5 * (travel[1] + travel[2]), 0.2) << "median travel";
}

// A ball trapped under the trunk comes out (mostly in front) when the robot walks back at the
// strategy's free_ball_speed (6 cm/s), within its free_ball_time (4.5 s); rotating on the spot
// keeps a ball under the trunk's centre there (BehaviourParams, docs/strategy.md).
TEST(WalkingInOde, ABallUnderTheTrunkIsWalkedOutBackwardAndNotByRotating) {
  Options o;
  o.gait = "backward";
  o.speed = 0.06;
  o.ball_under = true;
  for (int run = 0; run < 4; ++run) {
    const BallUnderResult b = run_ball_under(o, robot(), run);
    ASSERT_TRUE(b.freed) << "run " << run;
    EXPECT_LE(b.time_to_free, 4.5) << "run " << run;
    EXPECT_FALSE(b.fell);
  }
  o.gait = "rotate-cw";
  o.speed.reset();
  o.rate = 0.6;
  bool rotation_freed_all = true;
  for (int run = 0; run < 4; ++run) rotation_freed_all &= run_ball_under(o, robot(), run).freed;
  EXPECT_FALSE(rotation_freed_all);
}
