#include "services/robot/strategy/fixed_model.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "services/robot/strategy/behaviours.hpp"

namespace qs::strategy {
namespace {

// A robot localised at `pose` (field frame) that knows the ball at `p_FieldBall`.
WorldModel world(Team team, const Pose2& pose, std::optional<Eigen::Vector2d> p_FieldBall,
                 double certainty = 1.0) {
  WorldModel w;
  w.team = team;
  w.time = 10;
  w.self.X_FieldBody = pose;
  w.self.sigma = 0.03;
  if (p_FieldBall) {
    w.ball.known = true;
    w.ball.seen = certainty >= 1.0;
    w.ball.certainty = certainty;
    w.ball.p_Body = w.to_body(*p_FieldBall);
  }
  return w;
}

constexpr Team kRed = Team::kRed;
constexpr Team kBlue = Team::kBlue;

TEST(FixedModelTest, WingFromRobotNumber) {
  EXPECT_EQ(wing_of(1), Wing::kCentre);
  EXPECT_EQ(wing_of(2), Wing::kLeft);
  EXPECT_EQ(wing_of(3), Wing::kRight);
  EXPECT_EQ(wing_of(4), Wing::kLeft);
  EXPECT_EQ(wing_of(5), Wing::kRight);
  EXPECT_STREQ(wing_name(Wing::kLeft), "left");
}

TEST(FixedModelTest, Case3BallLostSearches) {
  const FixedModelParams p;
  EXPECT_EQ(choose_fixed_case(world(kBlue, {0, 0, 0}, std::nullopt), Wing::kCentre, p),
            FixedCase::kSearch);
  EXPECT_EQ(
      choose_fixed_case(world(kBlue, {0, 0, 0}, Eigen::Vector2d(0.5, 0), 0.29), Wing::kCentre, p),
      FixedCase::kSearch);
  EXPECT_EQ(role_of(FixedCase::kSearch), Role::kSearch);
}

TEST(FixedModelTest, TheHalfChangesOnlyWhenTheBallIsClearlyInTheOther) {
  // blue defends +x: a ball 5 cm into blue's half keeps an attacking robot attacking, and a
  // ball 5 cm into red's half keeps a defending one defending; 15 cm decides
  const FixedModelParams p;
  ASSERT_LT(0.05, p.half_hysteresis);
  ASSERT_GT(0.15, p.half_hysteresis);
  const auto at = [&](double x, std::optional<FixedCase> previous) {
    return choose_fixed_case(world(kBlue, {0, 0, 0}, Eigen::Vector2d(x, 0.0)), Wing::kCentre, p,
                             previous);
  };
  EXPECT_EQ(at(0.05, FixedCase::kAttack), FixedCase::kAttack);
  EXPECT_EQ(at(0.05, std::nullopt), FixedCase::kDefend);
  EXPECT_EQ(at(0.15, FixedCase::kAttack), FixedCase::kDefend);
  EXPECT_EQ(at(-0.05, FixedCase::kDefend), FixedCase::kDefend);
  EXPECT_EQ(at(-0.05, FixedCase::kSearch), FixedCase::kAttack);
  EXPECT_EQ(at(-0.15, FixedCase::kDefend), FixedCase::kAttack);
}

TEST(FixedModelTest, Case1BallInMyHalfDefendsCase2OtherHalfAttacks) {
  const FixedModelParams p;
  // blue defends +x
  EXPECT_EQ(choose_fixed_case(world(kBlue, {0, 0, 0}, Eigen::Vector2d(0.6, 0.1)), Wing::kCentre, p),
            FixedCase::kDefend);
  EXPECT_EQ(
      choose_fixed_case(world(kBlue, {0, 0, 0}, Eigen::Vector2d(-0.6, 0.1)), Wing::kCentre, p),
      FixedCase::kAttack);
  // the same model for red, mirrored
  EXPECT_EQ(choose_fixed_case(world(kRed, {0, 0, 0}, Eigen::Vector2d(0.6, 0.1)), Wing::kCentre, p),
            FixedCase::kAttack);
  EXPECT_EQ(role_of(FixedCase::kDefend), Role::kDefender);
  EXPECT_EQ(role_of(FixedCase::kAttack), Role::kKicker);
}

TEST(FixedModelTest, Case4LeftWingWaitsForABallOnTheRightAndTheMirrorCase) {
  const FixedModelParams p;
  // blue faces -x: its right is field +y
  const Eigen::Vector2d blue_right(-0.5, 0.5), blue_left(-0.5, -0.5);
  EXPECT_EQ(choose_fixed_case(world(kBlue, {0, 0, 0}, blue_right), Wing::kLeft, p),
            FixedCase::kWait);
  EXPECT_EQ(choose_fixed_case(world(kBlue, {0, 0, 0}, blue_left), Wing::kLeft, p),
            FixedCase::kAttack);
  EXPECT_EQ(choose_fixed_case(world(kBlue, {0, 0, 0}, blue_left), Wing::kRight, p),
            FixedCase::kWait);
  EXPECT_EQ(choose_fixed_case(world(kBlue, {0, 0, 0}, blue_right), Wing::kRight, p),
            FixedCase::kAttack);
  EXPECT_EQ(choose_fixed_case(world(kBlue, {0, 0, 0}, blue_right), Wing::kCentre, p),
            FixedCase::kAttack);
  // in the dead band nobody waits; the wait also holds in the own half
  EXPECT_EQ(choose_fixed_case(world(kBlue, {0, 0, 0}, Eigen::Vector2d(-0.5, 0.1)), Wing::kLeft, p),
            FixedCase::kAttack);
  EXPECT_EQ(choose_fixed_case(world(kBlue, {0, 0, 0}, Eigen::Vector2d(0.5, 0.5)), Wing::kLeft, p),
            FixedCase::kWait);
  // red's right is field -y
  EXPECT_EQ(choose_fixed_case(world(kRed, {0, 0, 0}, Eigen::Vector2d(0.5, -0.5)), Wing::kLeft, p),
            FixedCase::kWait);
  EXPECT_EQ(role_of(FixedCase::kWait), Role::kNone);
}

class FixedBehaviourTest : public ::testing::Test {
 protected:
  FixedBehaviourTest()
      : field_(model::default_field_model()),
        b_(kBlue, field_, Pose2{0.5, 0, std::numbers::pi}, {}) {}
  model::FieldModel field_;
  Behaviours b_;
};

TEST_F(FixedBehaviourTest, DefendStandsOnTheLineFromTheBallToTheOwnGoal) {
  // blue's goal at (1.4, 0); ball at (0.6, 0.4): the guard point lies guard_distance (0.6 m)
  // from the ball toward it
  const Eigen::Vector2d ball(0.6, 0.4), goal(1.4, 0);
  const Eigen::Vector2d guard = ball + b_.params().guard_distance * (goal - ball).normalized();
  const double facing_ball = std::atan2(ball.y() - guard.y(), ball.x() - guard.x());
  StrategyOutput out = b_.guard(world(kBlue, {guard.x(), guard.y(), facing_ball}, ball));
  EXPECT_EQ(out.motion.kind, MotionIntent::Kind::kStop) << "on the spot, facing the ball";
  out = b_.guard(world(kBlue, {guard.x(), guard.y(), facing_ball + std::numbers::pi}, ball));
  EXPECT_EQ(out.motion.kind, MotionIntent::Kind::kRotate) << "on the spot, turned away";
  // from the goal mouth it walks out toward the guard point
  out = b_.guard(world(kBlue, {1.25, 0.0, std::atan2(guard.y(), guard.x() - 1.25)}, ball));
  EXPECT_EQ(out.motion.kind, MotionIntent::Kind::kWalk);
  EXPECT_GT(out.motion.speed, 0);
  EXPECT_FALSE(out.kick);
}

TEST_F(FixedBehaviourTest, AttackKicksOnlyWithTheBallInFrontTowardTheOpponentGoal) {
  // blue attacks the yellow goal at -1.4: robot at (-0.2, 0.05) facing -x, ball 0.145 m ahead
  // in front of its left front paw (facing -x, its left is field -y: body y +0.05)
  StrategyOutput out =
      b_.kicker(world(kBlue, {-0.2, 0.05, std::numbers::pi}, Eigen::Vector2d(-0.345, 0.0)));
  EXPECT_TRUE(out.kick);
  EXPECT_TRUE(out.kick_left);
  // straight ahead, between the front legs: no kick (it would roll under the trunk)
  out = b_.kicker(world(kBlue, {-0.2, 0.0, std::numbers::pi}, Eigen::Vector2d(-0.32, 0.0)));
  EXPECT_FALSE(out.kick);
  // the same ball, the robot facing it from the goal side: it walks round instead
  out = b_.kicker(world(kBlue, {-0.5, 0.0, 0.0}, Eigen::Vector2d(-0.35, 0.0)));
  EXPECT_FALSE(out.kick);
  EXPECT_NE(out.motion.kind, MotionIntent::Kind::kStop);
}

TEST_F(FixedBehaviourTest, SearchTurnsAndSweepsWaitFacesTheBall) {
  WorldModel w = world(kBlue, {0, 0, 0}, std::nullopt);
  b_.start(Role::kSearch, 10);
  StrategyOutput a = b_.search(w);
  EXPECT_EQ(a.motion.kind, MotionIntent::Kind::kRotate);
  w.time = 10.75;  // a quarter of the sweep later
  StrategyOutput c = b_.search(w);
  EXPECT_NEAR(c.head.pan, b_.params().pan_limit, 1e-9);
  EXPECT_NEAR(a.head.pan, 0, 1e-9);

  StrategyOutput wait = b_.wait(world(kBlue, {0, 0, 0}, Eigen::Vector2d(0.5, 0.05)));
  EXPECT_EQ(wait.motion.kind, MotionIntent::Kind::kStop);
  EXPECT_GT(wait.head.pan, 0);  // looks at the ball, slightly left
  wait = b_.wait(world(kBlue, {0, 0, 0}, Eigen::Vector2d(0.0, -0.5)));
  EXPECT_EQ(wait.motion.kind, MotionIntent::Kind::kRotate);
  EXPECT_EQ(wait.motion.rotation, MotionIntent::Rotation::kCw);
}

}  // namespace
}  // namespace qs::strategy
