// The ball: rolling resistance, restitution off walls and robots, walls and goals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/physics/test/test_world.hpp"

namespace qs::physics {
namespace {

using namespace testing;

constexpr double kG = 9.81;

// Rolls the ball at the wall y = +width/2 and returns its velocity in the step before and
// the step after the impact (the first step in which vy changed sign).
struct Impact {
  Eigen::Vector3d before, after;
};
Impact roll_into_long_wall(PhysicsWorld& w, double angle_from_normal, double speed) {
  const double r = w.field().ball.radius;
  const double y_wall = 0.5 * w.field().width;
  w.set_ball({0, y_wall - r - 0.05, r},
             speed * Eigen::Vector3d(std::sin(angle_from_normal), std::cos(angle_from_normal), 0));
  Impact im;
  for (int i = 0; i < 500; ++i) {
    im.before = w.ball_state().velocity;
    w.step();
    im.after = w.ball_state().velocity;
    if (im.after.y() < 0) return im;
  }
  ADD_FAILURE() << "the ball never came back from the wall";
  return im;
}

TEST(PhysicsBall, RollingDeceleratesByRollingFrictionTimesG) {
  PhysicsWorld w(test_field(), test_robot());
  const auto& ball = w.field().ball;
  const double v0 = 1.0, x0 = -1.0, a = ball.rolling_friction * kG;  // 0.196 m/s^2
  w.set_ball({x0, 0, ball.radius}, {v0, 0, 0});
  for (int k = 1; k <= 20; ++k) {
    run(w, 0.1);
    const double t = w.time();
    const BallState s = w.ball_state();
    // v(t) = v0 - mu_r g t, x(t) = x0 + v0 t - mu_r g t^2 / 2
    EXPECT_NEAR(s.velocity.x(), v0 - a * t, 0.002) << "t = " << t;
    EXPECT_NEAR(s.position.x(), x0 + v0 * t - 0.5 * a * t * t, 0.002) << "t = " << t;
    EXPECT_NEAR(s.position.y(), 0.0, 1e-6);
    EXPECT_NEAR(s.position.z(), ball.radius, 0.001);
    // still rolling, not sliding: spin about y equals v / r
    EXPECT_NEAR(s.angular_velocity.y() * ball.radius, s.velocity.x(), 0.005);
    EXPECT_TRUE(s.on_ground);
  }
}

TEST(PhysicsBall, ComesToRestAfterTheHandComputedDistance) {
  PhysicsWorld w(test_field(), test_robot());
  const auto& ball = w.field().ball;
  const double v0 = 0.4, a = ball.rolling_friction * kG;
  const Eigen::Vector3d dir(std::cos(0.5), std::sin(0.5), 0);
  w.set_ball({-0.5, -0.2, ball.radius}, v0 * dir);
  run(w, v0 / a + 1.0);  // 2.04 s to stop, then a second at rest
  const BallState s = w.ball_state();
  EXPECT_LT(s.velocity.norm(), 1e-3);
  EXPECT_LT(s.angular_velocity.norm(), 0.05);
  const Eigen::Vector3d travelled = s.position - Eigen::Vector3d(-0.5, -0.2, ball.radius);
  EXPECT_NEAR(travelled.head<2>().norm(), v0 * v0 / (2 * a), 0.003);  // 0.408 m
  EXPECT_NEAR(travelled.head<2>().normalized().dot(dir.head<2>()), 1.0, 1e-6);
}

TEST(PhysicsBall, HeadOnWallBounceReturnsRestitutionTimesTheSpeed) {
  PhysicsWorld w(test_field(), test_robot());
  const double e = w.field().ball.restitution;  // 0.6
  const Impact im = roll_into_long_wall(w, 0.0, 1.0);
  EXPECT_NEAR(-im.after.y() / im.before.y(), e, 0.02);
  EXPECT_NEAR(im.after.x(), 0.0, 1e-9);
}

TEST(PhysicsBall, RollingBallReRollsAfterAFrictionlessWall) {
  // A rolling solid sphere keeps its forward spin through a frictionless impact; the carpet
  // then conserves the angular momentum about the contact point, m r v + I w with
  // I = 2/5 m r^2: v_final = (e - 2/5) / (7/5) * v_in = 0.143 v_in for e = 0.6.
  // Checked at a 2 ms step: at the match's 5 ms the ball comes back 0.027 m/s (20 %)
  // faster 0.2 s after the impact (docs/physics.md).
  PhysicsOptions o;
  o.step = 0.002;
  o.ball_wall_friction = 0;
  PhysicsWorld w(test_field(), test_robot(), o);
  const double e = w.field().ball.restitution;
  const double v_in = 1.0;
  const Impact im = roll_into_long_wall(w, 0.0, v_in);
  EXPECT_NEAR(-im.after.y(), e * im.before.y(), 0.02);
  run(w, 0.2);
  const double decel = w.field().ball.rolling_friction * kG * 0.2;
  EXPECT_NEAR(-w.ball_state().velocity.y(), (e - 0.4) / 1.4 * im.before.y() - decel, 0.01);
}

TEST(PhysicsBall, ElasticFrictionlessWallMirrorsTheAngle) {
  model::FieldModel f = test_field();
  f.ball.restitution = 1.0;
  PhysicsOptions o;
  o.ball_wall_friction = 0;
  for (double deg : {20.0, 45.0, 60.0}) {
    PhysicsWorld w(f, test_robot(), o);
    const Impact im = roll_into_long_wall(w, deg * M_PI / 180, 0.8);
    const double in = std::atan2(im.before.x(), im.before.y());
    const double out = std::atan2(im.after.x(), -im.after.y());
    EXPECT_NEAR(out, in, 0.5 * M_PI / 180) << deg << " degrees";
    EXPECT_NEAR(im.after.head<2>().norm(), im.before.head<2>().norm(), 0.02 * im.before.norm());
  }
}

TEST(PhysicsBall, ObliqueWallBounceMatchesRestitutionAndWallFriction) {
  // Normal: v_n' = e v_n. Tangential: Coulomb friction takes at most mu (1 + e) v_n.
  for (double deg : {30.0, 45.0}) {
    PhysicsWorld w(test_field(), test_robot());
    const double e = w.field().ball.restitution, mu = w.options().ball_wall_friction;
    const Impact im = roll_into_long_wall(w, deg * M_PI / 180, 0.9);
    const double vn = im.before.y(), vt = im.before.x();
    EXPECT_NEAR(-im.after.y(), e * vn, 0.03 * vn) << deg;
    EXPECT_LE(im.after.x(), vt + 1e-3) << deg;
    EXPECT_GE(im.after.x(), vt - mu * (1 + e) * vn - 1e-3) << deg;
    const double out = std::atan2(im.after.x(), -im.after.y());
    EXPECT_GT(out, std::atan2(vt - mu * (1 + e) * vn, e * vn) - 0.01) << deg;
    EXPECT_LT(out, std::atan2(vt, e * vn) + 0.01) << deg;
  }
}

TEST(PhysicsBall, GoalMouthLetsTheBallInAndTheGoalHoldsIt) {
  PhysicsWorld w(test_field(), test_robot());
  const auto& f = w.field();
  const double r = f.ball.radius;
  w.set_ball({0.8, 0.1, r}, {1.5, 0, 0});
  double max_x = 0;
  for (int i = 0; i < 2000; ++i) {
    w.step();
    max_x = std::max(max_x, w.ball_state().position.x());
  }
  EXPECT_GT(max_x, 0.5 * f.length + r);                         // crossed the goal line
  EXPECT_LT(max_x, 0.5 * f.length + f.goal_depth - r + 0.003);  // stopped by the back wall
  EXPECT_LT(std::abs(w.ball_state().position.y()), 0.5 * f.goal_width);
}

TEST(PhysicsBall, ShortWallBesideTheGoalSendsTheBallBack) {
  PhysicsWorld w(test_field(), test_robot());
  const auto& f = w.field();
  const double r = f.ball.radius;
  w.set_ball({-0.8, 0.6, r}, {-1.5, 0, 0});
  double min_x = 0;
  for (int i = 0; i < 1500; ++i) {
    w.step();
    min_x = std::min(min_x, w.ball_state().position.x());
  }
  EXPECT_GT(min_x, -0.5 * f.length + r - 0.003);
  EXPECT_GT(w.ball_state().position.x(), min_x + 0.02);  // came back
}

TEST(PhysicsBall, FastBallStaysInsideTheWalls) {
  PhysicsWorld w(test_field(), test_robot());
  const auto& f = w.field();
  w.set_ball({0, 0, f.ball.radius}, 3.0 * Eigen::Vector3d(0.8, 0.6, 0));
  for (int i = 0; i < 5000; ++i) {
    w.step();
    const Eigen::Vector3d p = w.ball_state().position;
    ASSERT_LT(std::abs(p.x()), 0.5 * f.length + f.goal_depth) << "step " << i;
    ASSERT_LT(std::abs(p.y()), 0.5 * f.width) << "step " << i;
    ASSERT_GT(p.z(), 0.0);
  }
}

TEST(PhysicsBall, RobotStopsTheBallAndIsReportedAsTouching) {
  PhysicsWorld w(test_field(), test_robot());
  // facing the ball; aimed at its left legs (straight down the middle it would roll
  // between the legs and under the trunk)
  const int r = w.add_robot(red(3), {0.4, 0, M_PI});
  const double radius = w.field().ball.radius;
  w.set_ball({0, -w.robot_model().hip_y, radius}, {1.0, 0, 0});
  bool touched = false;
  for (int i = 0; i < 500; ++i) {
    w.step();
    const auto& t = w.ball_touches();
    if (!t.empty()) {
      EXPECT_EQ(t, std::vector<int>{r});
      touched = true;
    }
  }
  EXPECT_TRUE(touched);
  EXPECT_LT(w.ball_state().position.x(), 0.4);
  EXPECT_FALSE(w.is_fallen(r));
}

TEST(PhysicsBall, NonFiniteBallStateIsIgnored) {
  PhysicsWorld w(test_field(), test_robot());
  w.set_ball({0.1, 0.2, w.field().ball.radius}, {0, 0, 0});
  w.set_ball({NAN, 0, 0}, {0, 0, 0});
  w.set_ball({0, 0, 0.1}, {0, INFINITY, 0});
  EXPECT_EQ(w.anomalies().nonfinite_inputs, 2u);
  EXPECT_NEAR(w.ball_state().position.x(), 0.1, 1e-12);
}

}  // namespace
}  // namespace qs::physics
