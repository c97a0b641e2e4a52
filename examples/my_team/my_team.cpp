// my_team: a team library (docs/your-team.md, step b). It adds to the strategy
//   the predicate `ball_in_opponent_third`: the ball is known and lies in the third of the
//                                           field before the goal we attack;
//   the role `sweeper`: hold a spot 0.5 m out from our goal on its line to the ball, facing
//                       the ball; clear the ball toward the opponent goal once it is closer
//                       than 0.5 m; search for it while it is lost.
// The rule file examples/my_team/rules.yaml names both; examples/my_team/match.yaml plays it.
#include <cmath>

#include "services/robot/strategy/team_api.hpp"

using namespace qs;
using namespace qs::strategy;

namespace {

constexpr double kSpotFromGoal = 0.5;  // m, the sweeper's spot from the goal centre
constexpr double kClearWithin = 0.5;   // m, the sweeper goes for a ball this close

// The ball in the team frame (x toward the goal we attack), through the pose estimate.
Eigen::Vector2d ball_in_team_frame(const TeamContext& c) {
  const Eigen::Vector2d p_Field = c.world.self.X_FieldBody.to_parent(c.world.ball.p_Body);
  return TeamFrame(c.robot.team).to_team(p_Field);
}

// A team-frame point in the body frame.
Eigen::Vector2d body_point(const TeamContext& c, const Eigen::Vector2d& p_Team) {
  return c.world.self.X_FieldBody.to_child(TeamFrame(c.robot.team).to_field(p_Team));
}

bool ball_in_opponent_third(const TeamContext& c) {
  return c.world.ball.known && c.world.ball.certainty >= 0.3 &&
         ball_in_team_frame(c).x() > c.field_length / 6;
}

StrategyOutput sweeper(const TeamContext& c) {
  const WorldModel& w = c.world;
  if (!c.behaviours.ball_usable(w)) return c.behaviours.search(w);
  const Eigen::Vector2d opponent_goal(c.field_length / 2, 0), own_goal(-c.field_length / 2, 0);
  if (w.ball.distance() < kClearWithin)
    return c.behaviours.approach_and_kick(w, body_point(c, opponent_goal));
  const Eigen::Vector2d to_ball = ball_in_team_frame(c) - own_goal;
  const Eigen::Vector2d spot = own_goal + kSpotFromGoal * to_ball.normalized();
  StrategyOutput out;
  const Eigen::Vector2d p_BodySpot = body_point(c, spot);
  out.motion = p_BodySpot.norm() > 0.08 ? c.behaviours.walk_to(p_BodySpot)
                                        : c.behaviours.face(w.ball.bearing());
  out.head = c.behaviours.look_at(w.ball.p_Body);
  return out;
}

void register_my_team(TeamRegistry& team) {
  team.add_predicate("ball_in_opponent_third", ball_in_opponent_third);
  team.add_role("sweeper", sweeper);
}

}  // namespace

QS_TEAM_LIBRARY(register_my_team)
