// The servo targets of one robot for one tick: what a validated joint command sets
// (sim/bridge/command_validator.hpp) and what the simulator core applies to the physics.
// Plain C++, no IDL: the core takes them as its per-robot input.
#pragma once

#include <array>

#include "common/model/robot_model.hpp"

namespace qs::sim {

struct ServoTargets {
  std::array<float, model::kLegJoints> leg{};  // rad
  float head_pan = 0;                          // rad
  float head_tilt = 0;                         // rad
};

}  // namespace qs::sim
