#include "services/robot/strategy/play_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace qs::strategy {
namespace {

Eigen::Vector2d unit(const Eigen::Vector2d& v, const Eigen::Vector2d& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Eigen::Vector2d(v / n) : fallback;
}

}  // namespace

Eigen::Vector2d behind_ball_point(const Eigen::Vector2d& ball, const Eigen::Vector2d& aim,
                                  double standoff) {
  return ball - standoff * unit(aim - ball, {1, 0});
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 1e-18 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

std::optional<Eigen::Vector2d> first_blocker(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                             const std::vector<Eigen::Vector2d>& obstacles,
                                             double corridor, double skip) {
  const Eigen::Vector2d u = unit(to - from, {1, 0});
  const double length = (to - from).norm();
  std::optional<Eigen::Vector2d> best;
  double best_s = 0;
  for (const Eigen::Vector2d& o : obstacles) {
    const double s = (o - from).dot(u);
    if (s <= skip || s > length + corridor) continue;
    if (distance_to_segment(o, from, to) > corridor) continue;
    if (!best || s < best_s) {
      best = o;
      best_s = s;
    }
  }
  return best;
}

std::optional<Eigen::Vector2d> open_shot(const Eigen::Vector2d& ball,
                                         const Eigen::Vector2d& goal_centre,
                                         const Eigen::Vector2d& mouth_dir, double half_mouth_usable,
                                         const std::vector<Eigen::Vector2d>& obstacles,
                                         double corridor, int samples) {
  const Eigen::Vector2d m = unit(mouth_dir, {0, 1});
  for (int i = 0; i <= samples; ++i) {
    const double off = samples > 0 ? half_mouth_usable * i / samples : 0.0;
    for (double side : {1.0, -1.0}) {
      const Eigen::Vector2d aim = goal_centre + side * off * m;
      if (!first_blocker(ball, aim, obstacles, corridor)) return aim;
      if (i == 0) break;  // the centre once
    }
  }
  return std::nullopt;
}

PassAim pass_blocker(const Eigen::Vector2d& ball, const Eigen::Vector2d& goal,
                     const Eigen::Vector2d& blocker, double clearance, double max_angle,
                     double lead, double previous_side, double hysteresis) {
  const Eigen::Vector2d u = unit(goal - ball, {1, 0});
  const Eigen::Vector2d n{-u.y(), u.x()};
  const Eigen::Vector2d d = blocker - ball;
  const double lateral = d.dot(n), along = std::max(d.dot(u), 1e-3);
  double side = previous_side != 0 ? previous_side : 1.0;
  if (std::abs(lateral) > hysteresis) side = lateral > 0 ? -1.0 : 1.0;
  // the line through the point `clearance` beside the blocker, on the chosen side
  const double angle =
      std::clamp(std::atan2(side * clearance + lateral, along), -max_angle, max_angle);
  const double c = std::cos(angle), s = std::sin(angle);
  return {ball + lead * Eigen::Vector2d(c * u.x() - s * u.y(), s * u.x() + c * u.y()), side};
}

Eigen::Vector2d detour(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                       const std::vector<Eigen::Vector2d>& obstacles, double clearance) {
  const auto o = first_blocker(from, to, obstacles, clearance);
  if (!o) return to;
  const Eigen::Vector2d u = unit(to - from, {1, 0});
  const Eigen::Vector2d n{-u.y(), u.x()};
  // pass on the side away from the obstacle (left of the way when it lies on it)
  const double side = (*o - from).dot(n) > 0 ? -1.0 : 1.0;
  return *o + side * clearance * n;
}

Eigen::Vector2d goalie_spot(const Eigen::Vector2d& ball, const Eigen::Vector2d& goal_centre,
                            const Eigen::Vector2d& out, double depth, double half_span) {
  const Eigen::Vector2d n = unit(out, {1, 0});
  const Eigen::Vector2d along{-n.y(), n.x()};
  const Eigen::Vector2d d = ball - goal_centre;
  const double ahead = d.dot(n);
  // on the ball's line at the goalie's depth; a ball nearer the line than that: its lateral
  const double lateral = ahead > depth ? d.dot(along) * depth / ahead : d.dot(along);
  return goal_centre + depth * n + std::clamp(lateral, -half_span, half_span) * along;
}

}  // namespace qs::strategy
