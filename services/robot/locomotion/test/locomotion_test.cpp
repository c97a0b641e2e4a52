#include "services/robot/locomotion/locomotion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace qs::locomotion {
namespace {

constexpr double kDt = 0.01;
const Eigen::Vector3d kUpright(0, 0, 9.81);
const Eigen::Vector3d kOnLeftSide(0, -9.81, 0);

void run(Locomotion& l, double seconds, const Eigen::Vector3d& accel = kUpright) {
  for (int i = 0; i < static_cast<int>(std::lround(seconds / kDt)); ++i) l.tick(kDt, accel);
}

bool within_limits(const model::RobotModel& m, const LegJoints& q) {
  for (int leg = 0; leg < 4; ++leg)
    for (int j = 0; j < 3; ++j)
      if (!(q[3 * leg + j] >= m.leg_limits[j].lower && q[3 * leg + j] <= m.leg_limits[j].upper))
        return false;
  return true;
}

TEST(Locomotion, WalksAndReportsMotionInfo) {
  const model::RobotModel m;
  Locomotion l(m);
  MotionRequest r;
  r.motion = MotionRequest::Motion::kWalk;
  r.speed = 0.06;
  l.set_request(r);
  for (int i = 0; i < 300; ++i) {
    const JointCommand& c = l.tick(kDt, kUpright);
    ASSERT_TRUE(within_limits(m, c.legs));
  }
  MotionInfo info = l.take_motion_info();
  EXPECT_EQ(info.activity, Activity::kGait);
  EXPECT_EQ(info.gait, GaitKind::kForward);
  EXPECT_NEAR(info.phase, 0.0, 1e-9);
  EXPECT_NEAR(info.odometry_dx, 0.06 * 3.0, 1e-6);
  EXPECT_GT(info.sway_amplitude, 0.005);
  EXPECT_EQ(info.unreachable_targets, 0);
  EXPECT_EQ(l.take_motion_info().odometry_dx, 0.0);  // taken

  // turning right: the request waits for T/4
  r.motion = MotionRequest::Motion::kTurnRight;
  r.turn_radius = 0.3;
  l.set_request(r);
  run(l, 0.1);
  info = l.info();
  EXPECT_TRUE(info.transition_pending);
  EXPECT_EQ(info.pending_gait, GaitKind::kTurnRight);
  run(l, 0.2);
  info = l.info();
  EXPECT_FALSE(info.transition_pending);
  EXPECT_EQ(info.gait, GaitKind::kTurnRight);
  EXPECT_NEAR(info.turn_radius, -0.3, 1e-12);
  EXPECT_NEAR(info.last_transition_delay, 0.25, 1e-9);
  EXPECT_LT(info.yaw_rate, 0.0);
}

TEST(Locomotion, KicksOnceFromTheStand) {
  const model::RobotModel m;
  LocomotionParameters p;
  p.gait.quick_stand_within = 0.0;  // the stop steps in place onto the stand footholds
  Locomotion l(m, p);
  MotionRequest r;
  r.motion = MotionRequest::Motion::kWalk;
  r.speed = 0.05;
  l.set_request(r);
  run(l, 1.3);
  r.motion = MotionRequest::Motion::kKick;
  l.set_request(r);
  bool kicked = false;
  for (int i = 0; i < 600; ++i) {
    l.tick(kDt, kUpright);
    kicked = kicked || l.info().activity == Activity::kKick;
  }
  EXPECT_TRUE(kicked);
  EXPECT_EQ(l.info().kicks, 1);
  EXPECT_EQ(l.info().activity, Activity::kGait);
  EXPECT_EQ(l.command().legs, l.stand_joints());
}

TEST(Locomotion, AKickFromACreepStartsWithinHalfACycleAndEndsOnItsFootholds) {
  // the approach to a kick creeps; its stop stands at once where the paws are, the kick
  // plays from there and ends on those footholds, which the gait holds on
  const model::RobotModel m;
  Locomotion l(m);
  MotionRequest r;
  r.motion = MotionRequest::Motion::kWalk;
  r.speed = 0.035;
  l.set_request(r);
  run(l, 2.3);
  r.motion = MotionRequest::Motion::kKick;
  l.set_request(r);
  int ticks_to_kick = -1;
  LegJoints before{};
  for (int i = 0; i < 600; ++i) {
    const LegJoints last = l.command().legs;
    l.tick(kDt, kUpright);
    if (ticks_to_kick < 0 && l.info().activity == Activity::kKick) {
      ticks_to_kick = i + 1;
      before = last;
    }
  }
  ASSERT_GT(ticks_to_kick, 0);
  EXPECT_LE(ticks_to_kick * kDt, 0.5 + 1e-9);
  EXPECT_EQ(l.info().kicks, 1);
  EXPECT_EQ(l.info().activity, Activity::kGait);
  EXPECT_NE(before, l.stand_joints());
  for (size_t j = 0; j < before.size(); ++j) EXPECT_NEAR(l.command().legs[j], before[j], 1e-6) << j;
}

TEST(Locomotion, AKickRequestIsLatchedUntilItHasPlayed) {
  // asked for while walking and replaced by a walk at once: the gait still stops and kicks
  const model::RobotModel m;
  Locomotion l(m);
  MotionRequest walk;
  walk.motion = MotionRequest::Motion::kWalk;
  walk.speed = 0.05;
  l.set_request(walk);
  run(l, 1.3);
  MotionRequest kick;
  kick.motion = MotionRequest::Motion::kKick;
  l.set_request(kick);
  l.set_request(walk);
  EXPECT_TRUE(l.info().kick_pending);
  EXPECT_EQ(l.info().kicks_requested, 1);
  bool kicked = false;
  for (int i = 0; i < 600; ++i) {
    l.tick(kDt, kUpright);
    kicked = kicked || l.info().activity == Activity::kKick;
  }
  EXPECT_TRUE(kicked);
  EXPECT_EQ(l.info().kicks, 1);
  EXPECT_EQ(l.info().kicks_dropped, 0);
  EXPECT_FALSE(l.info().kick_pending);
  EXPECT_EQ(l.info().gait, GaitKind::kForward) << "then the latest request";
}

TEST(Locomotion, AFallDropsAPendingKickAndSaysWhy) {
  const model::RobotModel m;
  Locomotion l(m);
  MotionRequest walk;
  walk.motion = MotionRequest::Motion::kWalk;
  walk.speed = 0.05;
  l.set_request(walk);
  run(l, 1.3);
  MotionRequest kick;
  kick.motion = MotionRequest::Motion::kKick;
  l.set_request(kick);
  run(l, 1.5, kOnLeftSide);
  const MotionInfo info = l.info();
  EXPECT_EQ(info.kicks_requested, 1);
  EXPECT_EQ(info.kicks, 0);
  EXPECT_EQ(info.kicks_dropped, 1);
  EXPECT_EQ(info.last_kick_drop, KickDrop::kFallen);
  EXPECT_FALSE(info.kick_pending);
  EXPECT_STREQ(to_string(info.last_kick_drop), "fallen");
}

TEST(Locomotion, StandsUpAfterFallingOnItsSide) {
  const model::RobotModel m;
  Locomotion l(m);
  MotionRequest r;
  r.motion = MotionRequest::Motion::kWalk;
  r.speed = 0.05;
  l.set_request(r);
  run(l, 1.0);
  run(l, 1.5, kOnLeftSide);  // filter, persistence, then the legs hold while it settles
  MotionInfo info = l.info();
  EXPECT_EQ(info.falls, 1);
  EXPECT_EQ(info.fallen_side, FallSide::kLeft);
  EXPECT_EQ(info.activity, Activity::kStandUp);
  EXPECT_EQ(info.stand_up_attempts, 1);
  EXPECT_EQ(info.gait, GaitKind::kStand);
  // the body rolls upright half-way through the stand-up; then the robot walks again
  run(l, 1.5, kOnLeftSide);
  EXPECT_EQ(l.info().activity, Activity::kStandUp);
  run(l, 4.0);
  info = l.info();
  EXPECT_EQ(info.falls, 1);
  EXPECT_EQ(info.activity, Activity::kGait);
  EXPECT_EQ(info.gait, GaitKind::kForward);
}

TEST(Locomotion, RollsOffItsBackOntoASideFirst) {
  const model::RobotModel m;
  Locomotion l(m);
  const Eigen::Vector3d on_back(0, 0, -9.81), on_right(0, 9.81, 0);
  run(l, 1.5, on_back);
  EXPECT_EQ(l.info().fallen_side, FallSide::kUpsideDown);
  EXPECT_EQ(l.info().activity, Activity::kStandUp);
  EXPECT_EQ(l.info().stand_up_attempts, 1);
  // the roll-over ends lying on the right side: the right-side stand-up follows
  run(l, 2.5, on_right);
  EXPECT_EQ(l.info().fallen_side, FallSide::kRight);
  run(l, 1.5, on_right);
  EXPECT_EQ(l.info().activity, Activity::kStandUp);
  EXPECT_EQ(l.info().stand_up_attempts, 2);
  EXPECT_EQ(l.info().falls, 1);
}

TEST(Locomotion, HeadFollowsTheTargetAtTheRateLimit) {
  const model::RobotModel m;
  Locomotion l(m);
  MotionRequest r;
  r.head_pan = 1.0;
  l.set_request(r);
  l.tick(kDt, kUpright);
  EXPECT_NEAR(l.command().head_pan, HeadParameters{}.max_rate * kDt, 1e-12);
  run(l, 2.0);
  EXPECT_NEAR(l.info().head_pan, 1.0, 1e-6);
  r.head_pan = 5.0;  // beyond the joint range
  l.set_request(r);
  run(l, 2.0);
  EXPECT_NEAR(l.info().head_pan, m.head_pan.upper, 1e-9);
}

TEST(Locomotion, CountsAndSurvivesBadInputs) {
  const model::RobotModel m;
  Locomotion l(m);
  l.tick(0.0, kUpright);
  l.tick(NAN, kUpright);
  l.tick(kDt, Eigen::Vector3d(NAN, 0, 0));
  EXPECT_EQ(l.info().rejected_inputs, 3);
  EXPECT_EQ(l.command().legs, l.stand_joints());
}

TEST(HeadControl, TurnRadiusTowardTheTarget) {
  // the circle tangent to the heading through a target 0.5 m away at 30 degrees
  EXPECT_NEAR(turn_radius_toward(M_PI / 6, 0.5), 0.5, 1e-12);
  EXPECT_LT(turn_radius_toward(-0.3, 1.0), 0.0);
  const GaitParameters p;
  EXPECT_EQ(approach_request(0.01, 1.0, 0.05, p).motion, MotionRequest::Motion::kWalk);
  const MotionRequest turn = approach_request(0.4, 1.0, 0.05, p);
  EXPECT_EQ(turn.motion, MotionRequest::Motion::kTurnLeft);
  EXPECT_NEAR(turn.turn_radius, 1.0 / (2 * std::sin(0.4)), 1e-12);
  EXPECT_EQ(approach_request(-1.2, 0.2, 0.05, p).motion, MotionRequest::Motion::kRotateCw);
}

}  // namespace
}  // namespace qs::locomotion
