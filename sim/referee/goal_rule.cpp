#include "sim/referee/goal_rule.hpp"

#include <cmath>

#include "common/util/check.hpp"

namespace qs::referee {

GoalRule::GoalRule(double goal_line_x, double mouth_width, double ball_radius)
    : goal_line_x_(goal_line_x), half_mouth_(0.5 * mouth_width), ball_radius_(ball_radius) {
  QS_CHECK(goal_line_x > 0 && mouth_width > 0 && ball_radius > 0);
}

GoalRule::GoalRule(const model::FieldModel& field)
    : GoalRule(0.5 * field.length, field.goal_width, field.ball.radius) {}

std::optional<Team> GoalRule::goal_at(const Eigen::Vector3d& ball) const {
  // NaN fails every comparison below and so is never a goal
  if (!(std::abs(ball.y()) < half_mouth_)) return std::nullopt;
  if (ball.x() > goal_line_x_ + ball_radius_) return Team::kRed;
  if (ball.x() < -goal_line_x_ - ball_radius_) return Team::kBlue;
  return std::nullopt;
}

std::optional<Team> GoalRule::update(const Eigen::Vector3d& ball) {
  if (!armed_) return std::nullopt;
  const auto scorer = goal_at(ball);
  if (scorer) armed_ = false;
  return scorer;
}

}  // namespace qs::referee
