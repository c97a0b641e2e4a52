#include "sim/referee/kickoff_formation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/model/field_model.hpp"

namespace qs::referee {
namespace {

std::vector<RobotKey> teams(int n) {
  std::vector<RobotKey> robots;
  for (int i = 1; i <= n; ++i) {
    robots.push_back({Team::kRed, i});
    robots.push_back({Team::kBlue, i});
  }
  return robots;
}

double distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Every property the header promises, for an N v N kick-off.
void expect_valid(const model::FieldModel& field, int n, Team kicking) {
  SCOPED_TRACE(std::to_string(n) + " v " + std::to_string(n) + ", " + team_name(kicking) +
               " kicks off");
  const KickoffFormation formation(field);
  const FormationParams& p = formation.params();
  const auto poses = formation.place(teams(n), kicking);
  ASSERT_EQ(poses.size(), static_cast<std::size_t>(2 * n));
  const double tol = 1e-9;
  for (const auto& [key, pose] : poses) {
    SCOPED_TRACE(key.name());
    // inside the field, in the own half
    EXPECT_LE(std::abs(pose.x), 0.5 * field.length - p.wall_margin + tol);
    EXPECT_LE(std::abs(pose.y), 0.5 * field.width - p.wall_margin + tol);
    EXPECT_LT(key.team == Team::kRed ? pose.x : -pose.x, 0.0);
    // no body inside the centre circle
    EXPECT_GE(std::hypot(pose.x, pose.y), p.centre_circle_radius + p.robot_radius - tol);
    // facing the attacked goal's centre
    const double goal_x = key.team == Team::kRed ? 0.5 * field.length : -0.5 * field.length;
    const double a = std::atan2(-pose.y, goal_x - pose.x);
    EXPECT_NEAR(std::remainder(pose.theta - a, 2 * std::numbers::pi), 0.0, 1e-9);
    EXPECT_LE(std::abs(pose.theta), std::numbers::pi + tol);
    // apart from everyone, both teams
    for (const auto& [other, other_pose] : poses) {
      if (other != key) {
        EXPECT_GE(distance(pose, other_pose), p.min_spacing - tol) << other.name();
      }
    }
  }
  // the kicking team's closest player to the centre is its forward, nearer than anyone
  // of the other team, and right at the circle
  auto closest = [&](Team team) {
    double best = 1e9;
    for (const auto& [key, pose] : poses)
      if (key.team == team) best = std::min(best, std::hypot(pose.x, pose.y));
    return best;
  };
  EXPECT_NEAR(closest(kicking), p.centre_circle_radius + p.robot_radius, 1e-9);
  EXPECT_GT(closest(other_team(kicking)), closest(kicking));
  // a goalie on each team (from 2 players up; a lone kicker plays forward)
  for (const Team team : {Team::kRed, Team::kBlue}) {
    if (n == 1 && team == kicking) continue;
    const Pose2& goalie = poses.at({team, 1});
    const double own_goal_x = team == Team::kRed ? -0.5 * field.length : 0.5 * field.length;
    EXPECT_NEAR(std::abs(goalie.x - own_goal_x), p.wall_margin, 1e-9) << team_name(team);
    EXPECT_NEAR(goalie.y, 0.0, 1e-12);
  }
}

TEST(KickoffFormation, ValidFor1v1) {
  const auto field = model::default_field_model();
  expect_valid(field, 1, Team::kRed);
  expect_valid(field, 1, Team::kBlue);
}

TEST(KickoffFormation, ValidFor3v3) {
  const auto field = model::default_field_model();
  expect_valid(field, 3, Team::kRed);
  expect_valid(field, 3, Team::kBlue);
}

TEST(KickoffFormation, ValidFor5v5) {
  const auto field = model::default_field_model();
  expect_valid(field, 5, Team::kRed);
  expect_valid(field, 5, Team::kBlue);
}

TEST(KickoffFormation, ValidFor11v11) {
  const auto field = model::default_field_model();
  expect_valid(field, 11, Team::kRed);
  expect_valid(field, 11, Team::kBlue);
}

TEST(KickoffFormation, ValidForEveryTeamSizeOnDefaultAndLargerFields) {
  auto field = model::default_field_model();
  for (int n = 1; n <= kMaxRobotNumber; ++n) expect_valid(field, n, Team::kRed);
  field.length = 9.0;
  field.width = 6.0;
  for (int n = 1; n <= kMaxRobotNumber; ++n) expect_valid(field, n, Team::kBlue);
}

TEST(KickoffFormation, ThreeVThreeHasGoalieForwardAndOneSpreadPlayer) {
  const KickoffFormation formation(model::default_field_model());
  const auto red = formation.team_poses(Team::kRed, 3, true);
  ASSERT_EQ(red.size(), 3u);
  EXPECT_DOUBLE_EQ(red[0].x, -1.25);  // goalie: 0.15 m in front of the yellow goal line
  EXPECT_DOUBLE_EQ(red[1].x, -0.35);  // forward: circle 0.25 m + body 0.1 m
  EXPECT_DOUBLE_EQ(red[1].y, 0.0);
  EXPECT_DOUBLE_EQ(red[1].theta, 0.0);
  // the third player stands between them, off the centre line
  EXPECT_GT(red[2].x, red[0].x);
  EXPECT_LT(red[2].x, red[1].x);
  EXPECT_GT(std::abs(red[2].y), 0.2);
}

TEST(KickoffFormation, BlueIsRedTurnedHalfATurn) {
  const KickoffFormation formation(model::default_field_model());
  const auto red = formation.team_poses(Team::kRed, 5, false);
  const auto blue = formation.team_poses(Team::kBlue, 5, false);
  ASSERT_EQ(red.size(), blue.size());
  for (std::size_t i = 0; i < red.size(); ++i) {
    EXPECT_DOUBLE_EQ(blue[i].x, -red[i].x);
    EXPECT_DOUBLE_EQ(blue[i].y, -red[i].y);
    EXPECT_NEAR(
        std::remainder(blue[i].theta - red[i].theta - std::numbers::pi, 2 * std::numbers::pi), 0.0,
        1e-12);
  }
}

TEST(KickoffFormation, DeterministicAndAssignedByAscendingNumber) {
  const KickoffFormation formation(model::default_field_model());
  // robots listed in any order get the slots of their number
  const std::vector<RobotKey> shuffled = {{Team::kBlue, 3}, {Team::kRed, 2},  {Team::kBlue, 1},
                                          {Team::kRed, 7},  {Team::kBlue, 2}, {Team::kRed, 1}};
  const auto a = formation.place(shuffled, Team::kBlue);
  const auto b = formation.place(shuffled, Team::kBlue);
  const auto red = formation.team_poses(Team::kRed, 3, false);
  ASSERT_EQ(a.size(), 6u);
  for (const auto& [key, pose] : a) {
    EXPECT_EQ(pose.x, b.at(key).x);
    EXPECT_EQ(pose.y, b.at(key).y);
    EXPECT_EQ(pose.theta, b.at(key).theta);
  }
  EXPECT_EQ(a.at({Team::kRed, 1}).x, red[0].x);
  EXPECT_EQ(a.at({Team::kRed, 2}).x, red[1].x);
  EXPECT_EQ(a.at({Team::kRed, 7}).x, red[2].x);
}

TEST(KickoffFormation, RejectsBadTeamSizesAndTooSmallFields) {
  const KickoffFormation formation(model::default_field_model());
  EXPECT_THROW(formation.team_poses(Team::kRed, 0, true), std::invalid_argument);
  EXPECT_THROW(formation.team_poses(Team::kRed, 12, true), std::invalid_argument);
  const KickoffFormation tiny(1.6, 0.8);
  EXPECT_NO_THROW(tiny.team_poses(Team::kRed, 2, true));
  try {
    tiny.team_poses(Team::kRed, 11, true);
    FAIL() << "11 robots fit a 1.6 m x 0.8 m field";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot hold 11 robots"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace qs::referee
