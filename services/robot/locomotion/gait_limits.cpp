#include "services/robot/locomotion/gait_limits.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace qs::locomotion {

double max_turn_speed(const GaitGeometry& geometry, const GaitParameters& params, double radius) {
  const Eigen::Vector2d centre = geometry.com + Eigen::Vector2d(0.0, radius);
  double outer = 0.0;
  for (const Eigen::Vector2d& n : geometry.neutral) outer = std::max(outer, (n - centre).norm());
  return params.max_speed() * radius / outer;
}

double max_orbit_rate(const GaitGeometry& geometry, const GaitParameters& params, double pivot) {
  const Eigen::Vector2d centre = geometry.com + Eigen::Vector2d(pivot, 0.0);
  double outer = 0.0;
  for (const Eigen::Vector2d& n : geometry.neutral) outer = std::max(outer, (n - centre).norm());
  return std::min(params.max_rotation_rate, params.max_speed() / outer);
}

double peak_joint_speed_ratio(const GaitPattern& pattern, const LegKinematics& kinematics,
                              int samples) {
  const auto& limits = kinematics.model().leg_limits;
  const double dt = pattern.period() / samples;
  double peak = 0.0;
  for (int leg = 0; leg < model::kLegs; ++leg) {
    Eigen::Vector3d prev = kinematics.angles(leg, pattern.paw(leg, 0.0)).q;
    for (int i = 1; i <= samples; ++i) {
      const Eigen::Vector3d q =
          kinematics.angles(leg, pattern.paw(leg, static_cast<double>(i) / samples)).q;
      for (int j = 0; j < model::kJointsPerLeg; ++j)
        peak = std::max(peak, std::abs(q[j] - prev[j]) / dt / limits[j].max_speed);
      prev = q;
    }
  }
  return peak;
}

namespace {

bool turning(GaitKind k) { return k == GaitKind::kTurnLeft || k == GaitKind::kTurnRight; }
bool rotating(GaitKind k) { return k == GaitKind::kRotateCcw || k == GaitKind::kRotateCw; }

// index of the grid radius at or below `radius` (>= min_turn_radius); radii beyond the
// last grid point (kTurnRadiusGridEnd) take its limit
long radius_index(double radius, const GaitParameters& params) {
  const double last = std::log(kTurnRadiusGridEnd / params.min_turn_radius);
  const double steps = std::min(std::log(radius / params.min_turn_radius), last);
  return static_cast<long>(std::floor(std::max(steps, 0.0) / std::log(kTurnRadiusStep) + 1e-9));
}

}  // namespace

double JointSpeedLimits::limit(GaitKind kind, double turn_radius, const GaitGeometry& geometry,
                               const GaitParameters& params, const LegKinematics& kinematics,
                               double pivot) {
  const long index = turning(kind)    ? radius_index(turn_radius, params)
                     : rotating(kind) ? std::lround(pivot / kPivotStep)
                                      : 0;
  const auto key = std::make_pair(static_cast<int>(kind), index);
  if (const auto it = found_.find(key); it != found_.end()) return it->second;
  ++searches_;
  GaitSpec s;
  s.kind = kind;
  double cap = 0.0;
  if (rotating(kind)) {
    s.pivot = kPivotStep * static_cast<double>(index);
    cap = max_orbit_rate(geometry, params, s.pivot);
  } else if (turning(kind)) {
    s.turn_radius = params.min_turn_radius * std::pow(kTurnRadiusStep, static_cast<double>(index));
    cap = std::min(params.max_speed(), max_turn_speed(geometry, params, s.turn_radius));
  } else {
    cap = params.max_speed();
  }
  const auto with = [&](double m) {
    GaitSpec t = s;
    (rotating(kind) ? t.rotation_rate : t.speed) = m;
    return t;
  };
  const auto too_fast = [&](double m) {
    return peak_joint_speed_ratio(GaitPattern(geometry, params, with(m)), kinematics) >
           params.joint_speed_fraction;
  };
  // The limit grows with the radius: the nearest limits found below and above this radius
  // bracket this one. Bisection to 1/4096 of the cap.
  double lo = 0.0, hi = cap;
  if (turning(kind)) {
    const auto above = found_.upper_bound(key);
    if (above != found_.end() && above->first.first == key.first) hi = std::min(hi, above->second);
    const auto below = found_.lower_bound(key);
    if (below != found_.begin() && std::prev(below)->first.first == key.first)
      lo = std::min(std::prev(below)->second, hi);
  }
  if (!too_fast(hi)) {
    lo = hi;
  } else {
    while (hi - lo > cap / 4096.0) {
      const double mid = 0.5 * (lo + hi);
      (too_fast(mid) ? hi : lo) = mid;
    }
  }
  found_.emplace(key, lo);
  return lo;
}

GaitSpec normalise_spec(const GaitSpec& spec, const GaitGeometry& geometry,
                        const GaitParameters& params, const LegKinematics* kinematics,
                        JointSpeedLimits* limits) {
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
      s.pivot =
          kPivotStep *
          std::round(std::clamp(finite_or(spec.pivot, 0.0), 0.0, params.max_pivot) / kPivotStep);
      s.rotation_rate = std::clamp(finite_or(spec.rotation_rate, 0.0), 0.0,
                                   max_orbit_rate(geometry, params, s.pivot));
      break;
    case GaitKind::kStand:
      break;
  }
  if (kinematics == nullptr || !s.moving()) return s;

  JointSpeedLimits once;
  const double m = (limits != nullptr ? *limits : once)
                       .limit(s.kind, s.turn_radius, geometry, params, *kinematics, s.pivot);
  double& value = rotating(s.kind) ? s.rotation_rate : s.speed;
  value = std::min(value, m);
  return s;
}

}  // namespace qs::locomotion
