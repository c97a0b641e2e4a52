// GoalRule: decides when a goal is scored, once per crossing.
//
// Reads: the ball centre each tick (m, field frame). Parameters: the goal lines at
// x = -/+ goal_line_x (yellow / blue goal), the mouth width, the ball radius.
// Provides: the scoring team at the first tick the ball lies wholly in a goal.
//
// A goal is the ball wholly past the goal line between the posts:
//   blue goal (red scores):   x >  goal_line_x + radius  and  |y| < mouth / 2
//   yellow goal (blue scores): x < -goal_line_x - radius  and  |y| < mouth / 2
// The line test is strict: a ball whose far side just touches the line is not in. The
// lateral test uses the ball centre: the goal is as wide as its mouth, so a ball wholly
// behind the line with its centre between the posts is inside the goal; asking for the
// whole ball between the posts (|y| < mouth/2 - radius) would miss a ball rolling in
// along the inner side wall. A ball that hits a post and comes back never gets wholly
// behind the line and is not a goal.
//
// Counted once: the rule disarms itself when it reports a goal and reports nothing more
// until arm(), which the referee calls at each kick-off reset. It starts disarmed.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "common/model/field_model.hpp"
#include "common/util/robot_id.hpp"

namespace qs::referee {

class GoalRule {
 public:
  GoalRule(double goal_line_x, double mouth_width, double ball_radius);
  explicit GoalRule(const model::FieldModel& field);

  // The team that scores if the ball lies wholly in a goal now; pure geometry.
  std::optional<Team> goal_at(const Eigen::Vector3d& ball) const;
  // While armed: the scoring team if the ball lies wholly in a goal, then disarmed.
  std::optional<Team> update(const Eigen::Vector3d& ball);

  void arm() { armed_ = true; }
  bool armed() const { return armed_; }

 private:
  double goal_line_x_;
  double half_mouth_;
  double ball_radius_;
  bool armed_ = false;
};

}  // namespace qs::referee
