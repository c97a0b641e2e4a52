#include "services/robot/locomotion/gait_limits.hpp"

#include <algorithm>
#include <cmath>

namespace qs::locomotion {

double max_turn_speed(const GaitGeometry& geometry, const GaitParameters& params, double radius) {
  const Eigen::Vector2d centre = geometry.com + Eigen::Vector2d(0.0, radius);
  double outer = 0.0;
  for (const Eigen::Vector2d& n : geometry.neutral) outer = std::max(outer, (n - centre).norm());
  return params.max_speed() * radius / outer;
}

double peak_joint_speed_ratio(const GaitPattern& pattern, const LegKinematics& kinematics,
                              int samples) {
  const auto& limits = kinematics.model().leg_limits;
  const double dt = pattern.period() / samples;
  double peak = 0.0;
  for (int leg = 0; leg < model::kLegs; ++leg) {
    Eigen::Vector3d prev = kinematics.solve(leg, pattern.paw(leg, 0.0)).q;
    for (int i = 1; i <= samples; ++i) {
      const Eigen::Vector3d q =
          kinematics.solve(leg, pattern.paw(leg, static_cast<double>(i) / samples)).q;
      for (int j = 0; j < model::kJointsPerLeg; ++j)
        peak = std::max(peak, std::abs(q[j] - prev[j]) / dt / limits[j].max_speed);
      prev = q;
    }
  }
  return peak;
}

GaitSpec normalise_spec(const GaitSpec& spec, const GaitGeometry& geometry,
                        const GaitParameters& params, const LegKinematics* kinematics) {
  const auto finite_or = [](double v, double fallback) { return std::isfinite(v) ? v : fallback; };
  GaitSpec s;
  s.kind = spec.kind;
  switch (spec.kind) {
    case GaitKind::kForward:
    case GaitKind::kBackward:
      s.speed = std::clamp(finite_or(spec.speed, 0.0), 0.0, params.max_speed());
      break;
    case GaitKind::kTurnLeft:
    case GaitKind::kTurnRight:
      s.turn_radius = std::max(finite_or(spec.turn_radius, 1e9), params.min_turn_radius);
      s.speed =
          std::clamp(finite_or(spec.speed, 0.0), 0.0,
                     std::min(params.max_speed(), max_turn_speed(geometry, params, s.turn_radius)));
      break;
    case GaitKind::kRotateCcw:
    case GaitKind::kRotateCw:
      s.rotation_rate =
          std::clamp(finite_or(spec.rotation_rate, 0.0), 0.0, params.max_rotation_rate);
      break;
    case GaitKind::kStand:
      break;
  }
  if (kinematics == nullptr || !s.moving()) return s;

  // lower the speed (or rate) by bisection until the joints keep up
  const bool rotating = s.kind == GaitKind::kRotateCcw || s.kind == GaitKind::kRotateCw;
  const auto with = [&](double m) {
    GaitSpec t = s;
    (rotating ? t.rotation_rate : t.speed) = m;
    return t;
  };
  const auto too_fast = [&](double m) {
    return peak_joint_speed_ratio(GaitPattern(geometry, params, with(m)), *kinematics) >
           params.joint_speed_fraction;
  };
  double hi = rotating ? s.rotation_rate : s.speed;
  if (!too_fast(hi)) return s;
  double lo = 0.0;
  for (int i = 0; i < 12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (too_fast(mid) ? hi : lo) = mid;
  }
  return with(lo);
}

}  // namespace qs::locomotion
