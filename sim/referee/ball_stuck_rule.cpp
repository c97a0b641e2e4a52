#include "sim/referee/ball_stuck_rule.hpp"

#include <cmath>
#include <numbers>

#include "common/util/check.hpp"
#include "sim/referee/time_limit.hpp"

namespace qs::referee {

BallStuckRule::BallStuckRule(double stuck_s) : stuck_s_(stuck_s) { QS_CHECK(stuck_s >= 0); }

void BallStuckRule::restart(double time) { since_ = time; }

bool BallStuckRule::update(double time) {
  if (stuck_s_ <= 0 || !reached(time - since_, stuck_s_)) return false;
  restart(time);
  return true;
}

namespace {

bool is_free(const Eigen::Vector2d& spot, const std::vector<Eigen::Vector2d>& robots,
             double clearance) {
  for (const auto& r : robots)
    if (r.allFinite() && (r - spot).norm() < clearance) return false;
  return true;
}

}  // namespace

Eigen::Vector2d free_ball_spot(const std::vector<Eigen::Vector2d>& robots, double clearance,
                               double length, double width, double margin) {
  const Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  if (is_free(centre, robots, clearance)) return centre;
  const double step = 0.05;  // m, between rings and between spots on a ring
  const double max_x = 0.5 * length - margin;
  const double max_y = 0.5 * width - margin;
  const double max_radius = std::hypot(max_x, max_y);
  // rings outward from the centre; the first free spot on the smallest ring wins
  for (int ring = 1; ring * step <= max_radius; ++ring) {
    const double radius = ring * step;
    const int spots = static_cast<int>(std::ceil(2 * std::numbers::pi * radius / step));
    for (int i = 0; i < spots; ++i) {
      const double a = 2 * std::numbers::pi * i / spots;
      const Eigen::Vector2d spot(radius * std::cos(a), radius * std::sin(a));
      if (std::abs(spot.x()) > max_x || std::abs(spot.y()) > max_y) continue;
      if (is_free(spot, robots, clearance)) return spot;
    }
  }
  return centre;
}

Eigen::Vector2d drop_spot(const Eigen::Vector2d& ball, const std::vector<Eigen::Vector2d>& spots,
                          const std::vector<Eigen::Vector2d>& robots, double clearance,
                          double length, double width, double margin) {
  const Eigen::Vector2d at = ball.allFinite() ? ball : Eigen::Vector2d::Zero();
  const Eigen::Vector2d* best = nullptr;
  for (const auto& spot : spots)
    if (is_free(spot, robots, clearance) &&
        (!best || (spot - at).squaredNorm() < (*best - at).squaredNorm()))
      best = &spot;
  return best ? *best : free_ball_spot(robots, clearance, length, width, margin);
}

}  // namespace qs::referee
