#include "services/robot/strategy/behaviours.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace qs::strategy {
namespace {

using Kind = MotionIntent::Kind;

WorldModel red_world(const Pose2& pose, std::optional<Eigen::Vector2d> p_FieldBall) {
  WorldModel w;
  w.team = Team::kRed;
  w.self.X_FieldBody = pose;
  w.self.sigma = 0.03;
  if (p_FieldBall) {
    w.ball.known = w.ball.seen = true;
    w.ball.certainty = 1;
    w.ball.p_Body = w.to_body(*p_FieldBall);
  }
  return w;
}

PlayerModel opponent_at(const WorldModel& w, const Eigen::Vector2d& field) {
  PlayerModel p;
  p.known = p.seen = true;
  p.certainty = 1;
  p.p_Body = w.to_body(field);
  return p;
}

class BehavioursTest : public ::testing::Test {
 protected:
  BehavioursTest()
      : field_(model::default_field_model()),
        home_{-0.5, 0, 0},
        b_(Team::kRed, field_, home_, {}) {}
  model::FieldModel field_;
  Pose2 home_;
  Behaviours b_;
};

TEST_F(BehavioursTest, WalkToPicksStraightTurnOrRotation) {
  MotionIntent m = b_.walk_to({1.0, 0.02});
  EXPECT_EQ(m.kind, Kind::kWalk);
  EXPECT_EQ(m.speed, b_.params().walk_speed);
  m = b_.walk_to({0.1, 0.005});
  EXPECT_EQ(m.speed, b_.params().approach_speed) << "slower near the target";
  // 0.4 rad to the left at 1 m: the circle through the target tangent to the body axis
  m = b_.walk_to({std::cos(0.4), std::sin(0.4)});
  EXPECT_EQ(m.kind, Kind::kTurn);
  EXPECT_NEAR(m.turn_radius, 1.0 / (2 * std::sin(0.4)), 1e-12);
  m = b_.walk_to({std::cos(0.4), -std::sin(0.4)});
  EXPECT_NEAR(m.turn_radius, -1.0 / (2 * std::sin(0.4)), 1e-12);
  m = b_.walk_to({0.1 * std::cos(0.5), 0.1 * std::sin(0.5)});
  EXPECT_EQ(m.turn_radius, 0.15) << "never below the gait's smallest radius";
  m = b_.walk_to({-1.0, -0.1});
  EXPECT_EQ(m.kind, Kind::kRotate);
  EXPECT_EQ(m.rotation, MotionIntent::Rotation::kCw);
  EXPECT_GT(m.rotation_rate, 0);
  EXPECT_EQ(b_.walk_to({0.03, 0.0}).kind, Kind::kStop);
}

TEST_F(BehavioursTest, LookAtPansTowardTheTargetAndTiltsDown) {
  const HeadRequest h = b_.look_at({0.075 + 0.5, 0.5});
  EXPECT_NEAR(h.pan, std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(h.tilt, -std::atan2(0.14 - 0.04, std::sqrt(0.5)), 1e-12);
  EXPECT_EQ(b_.look_at({-1.0, 0.01}).pan, 1.5) << "clamped at the pan limit";
}

TEST_F(BehavioursTest, GoToBallKicksWithTheLegOnTheBallsSide) {
  StrategyOutput out = b_.go_to_ball(red_world({0, 0, 0}, Eigen::Vector2d(0.145, 0.05)));
  EXPECT_TRUE(out.kick);
  EXPECT_TRUE(out.kick_left);
  EXPECT_EQ(out.motion.kind, Kind::kStop);
  out = b_.go_to_ball(red_world({0, 0, 0}, Eigen::Vector2d(0.145, -0.05)));
  EXPECT_TRUE(out.kick);
  EXPECT_FALSE(out.kick_left);
  // between the front legs: not in reach of a paw, too close to step in: it backs off
  out = b_.go_to_ball(red_world({0, 0, 0}, Eigen::Vector2d(0.07, 0.0)));
  EXPECT_FALSE(out.kick);
  EXPECT_EQ(out.motion.kind, Kind::kWalk);
  EXPECT_LT(out.motion.speed, 0);
  // ahead: it walks on; near the ball it steers onto its left paw's line (body y +0.05)
  out = b_.go_to_ball(red_world({0, 0, 0}, Eigen::Vector2d(0.6, 0.0)));
  EXPECT_FALSE(out.kick);
  EXPECT_EQ(out.motion.kind, Kind::kWalk);
  EXPECT_GT(out.motion.speed, 0);
  // the ball ahead a little to the right, the goal ahead: it walks on (its right paw's line,
  // body y -0.05, toward the ball); well off to the side: it first goes round toward behind
  out = b_.go_to_ball(red_world({0, 0, 0}, Eigen::Vector2d(0.5, -0.15)));
  EXPECT_TRUE(out.motion.kind == Kind::kWalk || out.motion.kind == Kind::kTurn);
  EXPECT_GT(out.motion.speed, 0);
  out = b_.go_to_ball(red_world({0, 0, 0}, Eigen::Vector2d(0.3, -0.3)));
  EXPECT_EQ(out.motion.kind, Kind::kRotate);
  // a ball in reach but the kick would go toward our own goal: no kick, it goes round
  out = b_.go_to_ball(red_world({0, 0, std::numbers::pi}, Eigen::Vector2d(-0.15, -0.05)));
  EXPECT_FALSE(out.kick);
  EXPECT_NE(out.motion.kind, Kind::kStop);
}

TEST_F(BehavioursTest, KickerApproachesFromBehindTheBallOnTheGoalLine) {
  // ball at (0.5, 0.3); robot at (0, 0.3) facing +x: behind it, but not on the line to (1.4, 0)
  const Eigen::Vector2d ball(0.5, 0.3);
  const Eigen::Vector2d u = (Eigen::Vector2d(1.4, 0) - ball).normalized();
  StrategyOutput out = b_.kicker(red_world({0, 0.3, 0}, ball));
  EXPECT_FALSE(out.kick);
  // it is behind the ball (within behind_angle of the line): it walks through the ball toward
  // the goal, turning right onto the line
  EXPECT_EQ(out.motion.kind, Kind::kTurn);
  EXPECT_LT(out.motion.turn_radius, 0);
  // 0.2 m in front of the ball, facing it: it goes round (the next waypoint on the circle
  // about the ball lies far to its side), not through it
  const Eigen::Vector2d front = ball + 0.2 * u;
  out = b_.kicker(red_world({front.x(), front.y(), std::atan2(-u.y(), -u.x())}, ball));
  EXPECT_FALSE(out.kick);
  EXPECT_EQ(out.motion.kind, Kind::kRotate);
  // on the line, 0.145 m behind the ball, beside it by the left paw's offset, facing along
  // it: kick with the left leg
  const Eigen::Vector2d n(-u.y(), u.x());
  const Eigen::Vector2d at = ball - 0.145 * u - 0.05 * n;
  out = b_.kicker(red_world({at.x(), at.y(), std::atan2(u.y(), u.x())}, ball));
  EXPECT_TRUE(out.kick);
  EXPECT_TRUE(out.kick_left);
  // the goal seen lately is used instead of the pose estimate
  WorldModel w = red_world({at.x(), at.y(), std::atan2(u.y(), u.x())}, ball);
  w.opponent_goal.known = true;
  w.opponent_goal.certainty = 1;
  w.opponent_goal.p_Body = {0.0, 1.0};  // vision says: the goal is to my left
  EXPECT_FALSE(b_.kicker(w).kick);
}

TEST_F(BehavioursTest, AtTheBallTooLongTheKickerTakesALooserAim) {
  // the ball in front of the left paw, the body 0.5 rad off the line to the goal beyond what
  // an angled kick reaches: no kick at first; held there, the aim's tolerance widens after
  // patience_delay until the kick comes
  const Eigen::Vector2d ball(0.5, 0.3);
  const Eigen::Vector2d u = (Eigen::Vector2d(1.4, 0) - ball).normalized();
  const double heading = std::atan2(u.y(), u.x()) + 0.5 + b_.params().kick_max_angle;
  const Eigen::Vector2d axis(std::cos(heading), std::sin(heading)), left(-axis.y(), axis.x());
  const Eigen::Vector2d at = ball - 0.145 * axis - 0.06 * left;
  double kicked_at = -1;
  for (int i = 0; i <= 100 && kicked_at < 0; ++i) {
    WorldModel w = red_world({at.x(), at.y(), heading}, ball);
    w.time = 0.1 * i;
    if (b_.kicker(w).kick) kicked_at = w.time;
  }
  const BehaviourParams& p = b_.params();
  EXPECT_GT(kicked_at, p.patience_delay) << "not at once: the aim is missed by 0.5 rad";
  EXPECT_LT(kicked_at, p.patience_delay + 0.5 / p.patience_rate + 0.2);
  // a robot that goes away from the ball and comes back waits again
  WorldModel away = red_world({-0.5, 0.3, 0}, ball);
  away.time = 20;
  b_.kicker(away);
  WorldModel back = red_world({at.x(), at.y(), heading}, ball);
  back.time = 20.1;
  EXPECT_FALSE(b_.kicker(back).kick);
}

TEST_F(BehavioursTest, AnAngledKickReachesAsFarAsThePawMovesOffTheBallsLine) {
  const BehaviourParams& p = b_.params();
  // a ball on the left paw's line: the paw reaches kick_angle_reach either side, up to the
  // largest angle
  auto [lo, hi] = b_.kick_angles({0.145, p.kick_paw_y});
  EXPECT_NEAR(hi, std::min(p.kick_max_angle, std::asin(p.kick_angle_reach / p.kick_contact_gap)),
              1e-12);
  EXPECT_NEAR(lo, -hi, 1e-12);
  // a ball 2 cm outside the left paw's line can go out to the left, hardly to the right
  std::tie(lo, hi) = b_.kick_angles({0.145, p.kick_paw_y + 0.02});
  EXPECT_NEAR(lo, 0.0, 1e-12);
  EXPECT_NEAR(hi, p.kick_max_angle, 1e-12);
  // the same on the right paw, mirrored
  std::tie(lo, hi) = b_.kick_angles({0.145, -p.kick_paw_y - 0.02});
  EXPECT_NEAR(hi, 0.0, 1e-12);
  EXPECT_NEAR(lo, -p.kick_max_angle, 1e-12);
}

TEST_F(BehavioursTest, AKickerOffItsAimByLessThanAnAngledKickKicksAtOnceTowardIt) {
  // the ball in front of the left paw, the goal 0.3 rad to the right of the body axis, 1.4 m
  // off (beyond shoot_range: loosely aimed, advance_aim): straight kicks would go on within
  // the tolerance; the kick asks for the angle that points at the goal
  const BehaviourParams& p = b_.params();
  const double heading = 0.3;
  const Eigen::Vector2d axis(std::cos(heading), std::sin(heading)), left(-axis.y(), axis.x());
  const Eigen::Vector2d ball = Eigen::Vector2d(0.0, 0.0);
  const Eigen::Vector2d at = ball - 0.145 * axis - p.kick_paw_y * left;
  StrategyOutput out = b_.kicker(red_world({at.x(), at.y(), heading}, ball));
  ASSERT_TRUE(out.kick);
  EXPECT_NEAR(out.kick_angle, -0.3, 0.02);
  // a shot (within shoot_range: aimed within the mouth, 0.33 rad from 0.7 m) 0.45 rad off:
  // straight kicks would not go; the angled kick goes at once, as far round as it reaches
  const Eigen::Vector2d near_ball(0.7, 0.0);
  const double h2 = 0.45;
  const Eigen::Vector2d a2(std::cos(h2), std::sin(h2)), l2(-a2.y(), a2.x());
  const Eigen::Vector2d at2 = near_ball - 0.145 * a2 - p.kick_paw_y * l2;
  BehaviourParams straight;
  straight.kick_max_angle = 0;
  Behaviours b(Team::kRed, field_, home_, straight);
  EXPECT_FALSE(b.kicker(red_world({at2.x(), at2.y(), h2}, near_ball)).kick);
  out = b_.kicker(red_world({at2.x(), at2.y(), h2}, near_ball));
  ASSERT_TRUE(out.kick);
  EXPECT_NEAR(out.kick_angle, -p.kick_max_angle, 1e-9);
}

TEST_F(BehavioursTest, InFrontOfTheBallTheWayRoundDoesNotFlipWithNoise) {
  // robot 0.2 m in front of the ball on the line to the goal, facing the ball: the shorter
  // way round flips from one side of the line to the other with a few millimetres of noise
  const Eigen::Vector2d ball(0.0, 0.0);
  const double facing = std::numbers::pi;  // toward -x, at the ball
  const auto way = [&](Behaviours& b, double dy) {
    const StrategyOutput out = b.go_to_ball(red_world({0.2, dy, facing}, ball));
    EXPECT_EQ(out.motion.kind, Kind::kRotate) << dy;
    return out.motion.rotation;
  };
  Behaviours left(Team::kRed, field_, home_, {}), right(Team::kRed, field_, home_, {});
  const auto a = way(left, 0.004), b = way(right, -0.004);
  ASSERT_NE(a, b) << "fresh robots on either side of the line go opposite ways";
  // once going round, the way taken is kept while the robot stays in front of the ball
  for (double dy : {-0.004, 0.003, -0.006, 0.001}) {
    EXPECT_EQ(way(left, dy), a) << dy;
    EXPECT_EQ(way(right, -dy), b) << dy;
  }
}

TEST_F(BehavioursTest, ABallInFrontIsGoneRoundByTheOrbitAboutTheBall) {
  // the robot 0.22 m from the ball on its goal side, facing it: it orbits the ball itself,
  // the pivot at the ball (less G's offset), the way round the shorter one
  const Eigen::Vector2d ball(0.5, 0.0);
  const BehaviourParams p;
  const Pose2 front{0.72, 0.03, std::numbers::pi};
  StrategyOutput out = b_.go_to_ball(red_world(front, ball));
  ASSERT_EQ(out.motion.kind, Kind::kRotate);
  const WorldModel w = red_world(front, ball);
  EXPECT_NEAR(out.motion.rotation_pivot, w.ball.p_Body.norm() - p.orbit_g_x, 1e-9);
  // a little to the left of the line to the goal (seen from the goal): the shorter way
  // round is on that side, counter-clockwise about the ball, the body turning left
  EXPECT_EQ(out.motion.rotation, MotionIntent::Rotation::kCcw);
  // an opponent on the way round: waypoints and detours, not the orbit
  WorldModel blocked = red_world(front, ball);
  blocked.opponents.push_back(opponent_at(blocked, {0.5, 0.22}));
  Behaviours fresh(Team::kRed, field_, home_, {});
  out = fresh.go_to_ball(blocked);
  EXPECT_FALSE(out.motion.kind == Kind::kRotate && out.motion.rotation_pivot > 0);
  // the ball 0.6 rad off the body axis: the robot first faces it, rotating in place toward it
  // (to the left: the ball lies on its left)
  out = fresh.go_to_ball(red_world({0.72, 0.03, std::numbers::pi - 0.6}, ball));
  ASSERT_EQ(out.motion.kind, Kind::kRotate);
  EXPECT_EQ(out.motion.rotation_pivot, 0.0);
  EXPECT_EQ(out.motion.rotation, MotionIntent::Rotation::kCcw);
  // too far for the orbit: no orbit
  out = fresh.go_to_ball(red_world({0.9, 0.03, std::numbers::pi}, ball));
  EXPECT_FALSE(out.motion.kind == Kind::kRotate && out.motion.rotation_pivot > 0);
  // switched off: the waypoints as before
  BehaviourParams off;
  off.orbit_gait = false;
  Behaviours b(Team::kRed, field_, home_, off);
  out = b.go_to_ball(red_world(front, ball));
  EXPECT_FALSE(out.motion.kind == Kind::kRotate && out.motion.rotation_pivot > 0);
}

TEST_F(BehavioursTest, DefenderClearsInOurHalfAndHoldsItsSpotOtherwise) {
  // ball at (-0.6, 0), robot between it and our goal, facing away from the goal, the ball in
  // front of its left paw: clear
  StrategyOutput out = b_.defender(red_world({-0.745, -0.05, 0}, Eigen::Vector2d(-0.6, 0)));
  EXPECT_TRUE(out.kick);
  // ball in their half: stand at (-0.7, y_ball / 2) facing it
  const Eigen::Vector2d ball(0.5, 0.4);
  const Eigen::Vector2d spot(-0.7, 0.2);
  out = b_.defender(
      red_world({spot.x(), spot.y(), std::atan2(ball.y() - spot.y(), ball.x() - spot.x())}, ball));
  EXPECT_EQ(out.motion.kind, Kind::kStop);
  EXPECT_FALSE(out.kick);
}

TEST_F(BehavioursTest, GoalieKeepsItsLineAndClearsACloseBall) {
  // ball far: 0.15 m out on the line from the goal's centre to the ball, facing the ball
  const Eigen::Vector2d ball(0.3, 0.8);
  const Eigen::Vector2d spot(-1.25, 0.8 * 0.15 / 1.7);
  StrategyOutput out = b_.goalie(
      red_world({spot.x(), spot.y(), std::atan2(ball.y() - spot.y(), ball.x() - spot.x())}, ball));
  EXPECT_EQ(out.motion.kind, Kind::kStop);
  out = b_.goalie(red_world({-1.25, -0.25, 0}, ball));
  EXPECT_NE(out.motion.kind, Kind::kStop);
  // close ball in our half: clear it
  out = b_.goalie(red_world({-1.245, 0.05, 0}, Eigen::Vector2d(-1.1, 0.0)));
  EXPECT_TRUE(out.kick);
  EXPECT_FALSE(out.kick_left);
}

TEST_F(BehavioursTest, WithdrawReturnsHomeThenFacesTheOpponentGoal) {
  StrategyOutput out = b_.withdraw(red_world({0.5, 0.5, std::numbers::pi}, std::nullopt));
  EXPECT_NE(out.motion.kind, Kind::kStop);
  out = b_.withdraw(red_world({home_.x, home_.y, std::numbers::pi}, std::nullopt));
  EXPECT_EQ(out.motion.kind, Kind::kRotate);
  out = b_.withdraw(red_world({home_.x, home_.y, 0.1}, std::nullopt));
  EXPECT_EQ(out.motion.kind, Kind::kStop);
}

TEST_F(BehavioursTest, InterceptGetsBetweenBallAndCarrierInterceptorCutsThePass) {
  WorldModel w = red_world({0, 0, 0}, Eigen::Vector2d(0.6, 0.0));
  w.opponents.push_back(opponent_at(w, {0.8, 0.2}));
  StrategyOutput out = b_.intercept(w);
  EXPECT_EQ(out.motion.kind, Kind::kWalk)
      << "the block point (0.67, 0.07) is almost straight ahead";
  // interceptor with a second opponent: halfway between the ball and that receiver
  w.opponents.push_back(opponent_at(w, {0.2, -0.6}));
  const Eigen::Vector2d mid(0.4, -0.3);
  WorldModel there = red_world({mid.x(), mid.y(), std::atan2(0.3, 0.2)}, Eigen::Vector2d(0.6, 0.0));
  there.opponents = {opponent_at(there, {0.8, 0.2}), opponent_at(there, {0.2, -0.6})};
  out = b_.interceptor(there);
  EXPECT_EQ(out.motion.kind, Kind::kStop);
  // nobody to pass to: on the line from the ball to our goal, 0.4 m from the ball
  const Eigen::Vector2d ball(0.6, 0.0);
  const Eigen::Vector2d cut = ball + 0.4 * (Eigen::Vector2d(-1.4, 0) - ball).normalized();
  WorldModel alone = red_world({cut.x(), cut.y(), 0}, ball);
  alone.opponents = {opponent_at(alone, {0.8, 0.2})};
  EXPECT_EQ(b_.interceptor(alone).motion.kind, Kind::kStop);
}

TEST_F(BehavioursTest, SearchGoesToAStaleBallAndTurnsWhenItIsLost) {
  WorldModel w = red_world({0.5, 0, 0}, Eigen::Vector2d(1.0, 0));
  w.ball.seen = false;
  w.ball.certainty = 0.1;  // stale
  EXPECT_EQ(b_.search(w).motion.kind, Kind::kWalk);
  w.ball = ObjectModel{};
  b_.start(Role::kSearch, 0);
  w.time = 1;
  EXPECT_EQ(b_.search(w).motion.kind, Kind::kRotate);
  w.time = b_.params().search_rotate_time + 1;  // then toward the centre spot, behind the robot
  EXPECT_EQ(b_.search(w).motion.kind, Kind::kRotate);
  w.self.X_FieldBody = Pose2{1.0, 0, std::numbers::pi};
  EXPECT_EQ(b_.search(w).motion.kind, Kind::kWalk);
}

TEST_F(BehavioursTest, ATrappedBallIsFreedByWalkingStraightOut) {
  // under the front half of the trunk: walk back; under the hind half: walk forward
  WorldModel w = red_world({0, 0, 0}, Eigen::Vector2d(0.03, 0.01));
  w.ball.last_seen = w.time = 5;
  std::optional<StrategyOutput> out = b_.free_trapped_ball(w);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->motion.kind, Kind::kWalk);
  EXPECT_LT(out->motion.speed, 0);
  EXPECT_EQ(out->head.tilt, b_.params().tilt_min) << "looks down for it";
  w.ball.p_Body = {-0.08, 0.0};
  out = b_.free_trapped_ball(w);
  ASSERT_TRUE(out);
  EXPECT_GT(out->motion.speed, 0);
  // seen in front of the paws: free, nothing to do
  w.ball.p_Body = {0.13, 0.05};
  EXPECT_FALSE(b_.free_trapped_ball(w));
  // believed there but not in the picture (the camera cannot look that low): it is nearer
  w.ball.seen = false;
  out = b_.free_trapped_ball(w);
  ASSERT_TRUE(out);
  EXPECT_LT(out->motion.speed, 0);
  // beside the body, or seen long ago: not trapped
  w.ball.p_Body = {0.0, 0.2};
  EXPECT_FALSE(b_.free_trapped_ball(w));
  w.ball.p_Body = {0.0, 0.0};
  w.time = 5 + b_.params().under_memory + 1;
  EXPECT_FALSE(b_.free_trapped_ball(w));
}

TEST_F(BehavioursTest, ABallStraightAheadIsPlayedWithAPawNotTheChest) {
  // in reach between the paws, the aim loose: turn on the spot to bring it before a paw
  StrategyOutput out = b_.go_to_ball(red_world({0, 0, 0}, Eigen::Vector2d(0.14, 0.0)));
  EXPECT_FALSE(out.kick);
  EXPECT_EQ(out.motion.kind, Kind::kRotate);
  // with straight kicks only, the kicker's tight aim (a shot, within shoot_range of the goal)
  // forbids that turn: it walks on, its paw's line beside the ball
  BehaviourParams straight;
  straight.kick_max_angle = 0;
  Behaviours b(Team::kRed, field_, home_, straight);
  out = b.kicker(red_world({0.5, 0, 0}, Eigen::Vector2d(0.64, 0.0)));
  EXPECT_FALSE(out.kick);
  EXPECT_NE(out.motion.kind, Kind::kRotate);
  // an angled kick brings the ball back onto that aim after the turn: the turn is taken
  out = b_.kicker(red_world({0.5, 0, 0}, Eigen::Vector2d(0.64, 0.0)));
  EXPECT_FALSE(out.kick);
  EXPECT_EQ(out.motion.kind, Kind::kRotate);
  // in front of the left paw and aimed: kick with the left leg; farther than the paw reaches: no
  out = b_.kicker(red_world({0, 0, 0}, Eigen::Vector2d(0.145, 0.05)));
  EXPECT_TRUE(out.kick);
  EXPECT_TRUE(out.kick_left);
  EXPECT_FALSE(b_.kicker(red_world({0, 0, 0}, Eigen::Vector2d(0.21, 0.05))).kick);
}

TEST_F(BehavioursTest, APawTurnBegunGoesOnWhileTheBallJittersJustOutOfReach) {
  const BehaviourParams& p = b_.params();
  const double reach = std::hypot(p.kick_max_x, p.kick_paw_y) + p.paw_turn_reach;
  const Eigen::Vector2d beyond(reach + 0.5 * p.paw_turn_keep, 0.0);  // between the paws
  // a fresh robot with the ball that far does not turn on the spot for it (paw_turn_rate)
  Behaviours fresh(Team::kRed, field_, home_, {});
  StrategyOutput out = fresh.go_to_ball(red_world({0, 0, 0}, beyond));
  EXPECT_FALSE(out.motion.kind == Kind::kRotate && out.motion.rotation_rate == p.paw_turn_rate);
  // one that began a paw turn with the ball in reach goes on turning when its belief of the
  // ball flickers to there
  out = b_.go_to_ball(red_world({0, 0, 0}, Eigen::Vector2d(0.15, 0.0)));
  ASSERT_EQ(out.motion.kind, Kind::kRotate);
  out = b_.go_to_ball(red_world({0, 0, 0}, beyond));
  EXPECT_EQ(out.motion.kind, Kind::kRotate);
  EXPECT_EQ(out.motion.rotation_rate, p.paw_turn_rate);
}

TEST_F(BehavioursTest, SearchSweepsFarAndNearInTurnAndLooksAtAStaleBall) {
  EXPECT_EQ(b_.search_sweep(0.3).tilt, b_.params().scan_tilt);
  EXPECT_EQ(b_.search_sweep(1.3).tilt, b_.params().near_tilt);
  EXPECT_NEAR(b_.search_sweep(1.25).pan, b_.params().pan_limit, 1e-9);
  // a stale ball: walk there looking at the spot, not sweeping
  WorldModel w = red_world({0, 0, 0}, Eigen::Vector2d(0.8, 0.3));
  w.ball.seen = false;
  w.ball.certainty = 0.1;
  const StrategyOutput out = b_.search(w);
  EXPECT_NEAR(out.head.pan, b_.look_at(w.ball.p_Body).pan, 1e-12);
  EXPECT_NE(out.motion.kind, Kind::kStop);
}

TEST_F(BehavioursTest, UnusableBallMakesBallRolesSearch) {
  WorldModel w = red_world({0, 0, 0}, std::nullopt);
  b_.start(Role::kSearch, 0);
  for (Role r : {Role::kGoToBall, Role::kKicker, Role::kIntercept, Role::kInterceptor}) {
    EXPECT_EQ(b_.run(r, w).motion.kind, Kind::kRotate) << role_name(r);
  }
}

}  // namespace
}  // namespace qs::strategy
