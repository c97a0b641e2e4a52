// The geometry of attacking and defending play (play_geometry.hpp).
#include "services/robot/strategy/play_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace qs::strategy {
namespace {

using V = Eigen::Vector2d;

TEST(PlayGeometry, BehindTheBallLiesOnTheLineFromTheAimThroughTheBall) {
  const V ball{0.5, 0.2}, aim{1.4, 0.0};
  const V p = behind_ball_point(ball, aim, 0.3);
  EXPECT_NEAR((p - ball).norm(), 0.3, 1e-12);
  // collinear, and the ball between the point and the aim
  const V u = (aim - ball).normalized();
  EXPECT_NEAR(u.x() * (p - ball).y() - u.y() * (p - ball).x(), 0.0, 1e-12);
  EXPECT_LT((p - ball).dot(u), 0.0);
}

TEST(PlayGeometry, ABlockerIsOnlyWhatLiesInTheCorridorAheadOfTheStart) {
  const V from{0, 0}, to{1, 0};
  EXPECT_FALSE(first_blocker(from, to, {}, 0.1));
  EXPECT_TRUE(first_blocker(from, to, {V{0.5, 0.08}}, 0.1));
  EXPECT_FALSE(first_blocker(from, to, {V{0.5, 0.15}}, 0.1));       // outside the corridor
  EXPECT_FALSE(first_blocker(from, to, {V{-0.2, 0.0}}, 0.1));       // behind the start
  EXPECT_FALSE(first_blocker(from, to, {V{0.05, 0.0}}, 0.1, 0.1));  // at the start, skipped
  EXPECT_FALSE(first_blocker(from, to, {V{1.5, 0.0}}, 0.1));        // beyond the end
  // the nearest of two
  const auto b = first_blocker(from, to, {V{0.8, 0.0}, V{0.3, -0.05}}, 0.1);
  ASSERT_TRUE(b);
  EXPECT_DOUBLE_EQ(b->x(), 0.3);
}

TEST(PlayGeometry, TheOpenShotGoesPastAGuardOnTheCentreLine) {
  const V ball{0, 0}, goal{1.4, 0}, mouth{0, 1};
  // nothing in the way: the centre
  const auto free = open_shot(ball, goal, mouth, 0.22, {}, 0.1);
  ASSERT_TRUE(free);
  EXPECT_NEAR(free->y(), 0.0, 1e-12);
  // a guard 0.3 m ahead on the line: a point off the centre whose line clears it
  const V guard{0.3, 0.0};
  const auto past = open_shot(ball, goal, mouth, 0.22, {guard}, 0.04);
  ASSERT_TRUE(past);
  EXPECT_GT(std::abs(past->y()), 0.0);
  EXPECT_GT(distance_to_segment(guard, ball, *past), 0.04);
  EXPECT_LE(std::abs(past->y()), 0.22 + 1e-12);
  // a guard right in front of the ball covers the whole mouth
  EXPECT_FALSE(open_shot(ball, goal, mouth, 0.22, {V{0.12, 0.0}}, 0.1));
}

TEST(PlayGeometry, TheWayPastABlockerClearsItsSideByTheClearance) {
  const V ball{0, 0}, goal{1, 0};
  // blocker 0.5 m ahead, a little left: pass on its right, the line 0.2 m off its centre
  const PassAim a = pass_blocker(ball, goal, V{0.5, 0.05}, 0.2, 0.9, 0.5, 0, 0.03);
  EXPECT_EQ(a.side, -1.0);
  EXPECT_NEAR(a.point.norm(), 0.5, 1e-12);
  EXPECT_NEAR(std::atan2(a.point.y(), a.point.x()), std::atan2(-0.15, 0.5), 1e-12);
  EXPECT_GT(distance_to_segment(V{0.5, 0.05}, ball, 10 * a.point),
            0.19);  // 0.2 across the goal line
  // a right-hand blocker: the left
  EXPECT_EQ(pass_blocker(ball, goal, V{0.5, -0.05}, 0.2, 0.9, 0.5, 0, 0.03).side, 1.0);
  // on the line within the hysteresis: the side taken before, either way
  EXPECT_EQ(pass_blocker(ball, goal, V{0.5, 0.02}, 0.2, 0.9, 0.5, 1, 0.03).side, 1.0);
  EXPECT_EQ(pass_blocker(ball, goal, V{0.5, -0.02}, 0.2, 0.9, 0.5, -1, 0.03).side, -1.0);
  EXPECT_EQ(pass_blocker(ball, goal, V{0.5, 0.0}, 0.2, 0.9, 0.5, 0, 0.03).side, 1.0);
  // a blocker close in front: the turn is capped
  const PassAim c = pass_blocker(ball, goal, V{0.1, 0.0}, 0.2, 0.9, 0.5, -1, 0.03);
  EXPECT_NEAR(std::atan2(c.point.y(), c.point.x()), -0.9, 1e-12);
  EXPECT_GT(c.point.x(), 0.0);  // still forward
}

TEST(PlayGeometry, TheDetourPassesBesideTheObstacle) {
  const V from{0, 0}, to{1, 0};
  EXPECT_EQ(detour(from, to, {}, 0.25), to);
  EXPECT_EQ(detour(from, to, {V{0.5, 0.4}}, 0.25), to);  // not in the way
  // slightly right of the way: pass on its left
  const V w = detour(from, to, {V{0.5, -0.05}}, 0.25);
  EXPECT_NEAR(w.x(), 0.5, 1e-12);
  EXPECT_NEAR(w.y(), 0.2, 1e-12);
  // slightly left: pass on its right
  EXPECT_LT(detour(from, to, {V{0.5, 0.05}}, 0.25).y(), 0.0);
}

TEST(PlayGeometry, TheGoalieStandsOnTheLineFromTheGoalToTheBall) {
  const V goal{-1.4, 0}, out{1, 0};
  // ball straight out: the centre of the line
  V s = goalie_spot({0, 0}, goal, out, 0.15, 0.25);
  EXPECT_NEAR(s.x(), -1.25, 1e-12);
  EXPECT_NEAR(s.y(), 0.0, 1e-12);
  // ball to the left: on the ball's line (collinear with goal centre and ball)
  const V ball{-0.8, 0.4};
  s = goalie_spot(ball, goal, out, 0.15, 0.25);
  EXPECT_NEAR(s.x(), -1.25, 1e-12);
  EXPECT_NEAR(s.y(), 0.4 * 0.15 / 0.6, 1e-12);
  // far to the side and near: clamped to the span
  s = goalie_spot({-1.3, 0.8}, goal, out, 0.15, 0.25);
  EXPECT_NEAR(s.y(), 0.25, 1e-12);
  // mirrored for the other goal
  s = goalie_spot({0.8, -0.4}, V{1.4, 0}, V{-1, 0}, 0.15, 0.25);
  EXPECT_NEAR(s.x(), 1.25, 1e-12);
  EXPECT_NEAR(s.y(), -0.1, 1e-12);
}

}  // namespace
}  // namespace qs::strategy
