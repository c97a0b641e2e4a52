// Shared set-up for the gait tests: the default robot, parameters and geometry, and the
// gaits every property is checked on.
#pragma once

#include <string>
#include <vector>

#include "services/robot/locomotion/gait_generator.hpp"
#include "services/robot/locomotion/gait_limits.hpp"
#include "services/robot/locomotion/gait_pattern.hpp"
#include "services/robot/locomotion/leg_kinematics.hpp"

namespace qs::locomotion::testing {

struct GaitWorld {
  model::RobotModel model;
  GaitParameters params;
  LegKinematics kin{model};
  GaitGeometry geo = make_gait_geometry(kin, params);

  GaitPattern pattern(const GaitSpec& s) const { return GaitPattern(geo, params, s); }
};

struct NamedGait {
  std::string name;
  GaitSpec spec;
};

// Every gait at its default and extreme settings, made feasible as the generator of
// Locomotion (with kinematics) makes them.
inline std::vector<NamedGait> all_gaits(const GaitParameters& p, const GaitGeometry& geo,
                                        const LegKinematics& kin) {
  const double v = p.default_speed(), vmax = p.max_speed(), r = p.min_turn_radius;
  std::vector<NamedGait> gaits = {
      {"forward", {GaitKind::kForward, v, 0, 0}},
      {"forward-max", {GaitKind::kForward, vmax, 0, 0}},
      {"in-place", {GaitKind::kForward, 0, 0, 0}},
      {"backward", {GaitKind::kBackward, v, 0, 0}},
      {"backward-max", {GaitKind::kBackward, vmax, 0, 0}},
      {"turn-left-0.5", {GaitKind::kTurnLeft, v, 0.5, 0}},
      {"turn-left-min", {GaitKind::kTurnLeft, v, r, 0}},
      {"turn-left-min-max", {GaitKind::kTurnLeft, vmax, r, 0}},
      {"turn-right-0.5", {GaitKind::kTurnRight, v, 0.5, 0}},
      {"turn-right-min", {GaitKind::kTurnRight, v, r, 0}},
      {"turn-right-min-max", {GaitKind::kTurnRight, vmax, r, 0}},
      {"rotate-ccw", {GaitKind::kRotateCcw, 0, 0, 0.5}},
      {"rotate-ccw-max", {GaitKind::kRotateCcw, 0, 0, p.max_rotation_rate}},
      {"rotate-cw", {GaitKind::kRotateCw, 0, 0, 0.5}},
      {"rotate-cw-max", {GaitKind::kRotateCw, 0, 0, p.max_rotation_rate}},
      {"orbit-ccw-0.15", {GaitKind::kRotateCcw, 0, 0, p.max_rotation_rate, 0.15}},
      {"orbit-cw-0.2", {GaitKind::kRotateCw, 0, 0, p.max_rotation_rate, 0.2}},
      {"orbit-ccw-max", {GaitKind::kRotateCcw, 0, 0, p.max_rotation_rate, p.max_pivot}},
  };
  for (NamedGait& g : gaits) g.spec = normalise_spec(g.spec, geo, p, &kin);
  return gaits;
}

// Runs the generator `seconds` at `dt`, calling f() after every tick.
template <class F>
void run(GaitGenerator& g, double seconds, double dt, F f) {
  const int ticks = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < ticks; ++i) {
    g.step(dt);
    f();
  }
}

}  // namespace qs::locomotion::testing
