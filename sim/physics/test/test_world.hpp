// Shared set-up for the physics tests: the default field and robot, and small helpers.
#pragma once

#include <cmath>

#include "sim/physics/physics_world.hpp"

namespace qs::physics::testing {

inline model::FieldModel test_field() { return model::default_field_model(); }
inline model::RobotModel test_robot() { return model::RobotModel{}; }

inline RobotKey red(int n) { return RobotKey{Team::kRed, n}; }
inline RobotKey blue(int n) { return RobotKey{Team::kBlue, n}; }

inline std::array<double, kLegJoints> stand_targets(const model::RobotModel& m) {
  std::array<double, kLegJoints> q{};
  for (int i = 0; i < kLegJoints; ++i) q[i] = m.stand_pose[i % 3];
  return q;
}

// Angle between the trunk's z axis and the field's z axis, rad.
inline double tilt(const TrunkState& t) {
  const Eigen::Vector3d up = t.X_FieldTrunk.orientation * Eigen::Vector3d::UnitZ();
  return std::acos(std::min(1.0, std::max(-1.0, up.z())));
}

inline void run(PhysicsWorld& w, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / w.options().step));
  for (int i = 0; i < n; ++i) w.step();
}

}  // namespace qs::physics::testing
