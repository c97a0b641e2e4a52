// Small planar geometry and a deterministic random source for the strategy library.
//
// Frames (all SI: m, rad):
//   field frame  common/model/field_model.hpp: origin at the centre spot, x toward the blue
//                goal, y to the left seen from the yellow goal;
//   team frame   the field frame turned so that x points at the goal the team attacks: the
//                same as the field frame for red, turned half a turn about the centre spot
//                for blue. "My half" is x < 0, "left" is y > 0 in this frame;
//   body frame   the robot's trunk: origin at its centre, x forward, y left.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/util/pose2.hpp"
#include "common/util/robot_id.hpp"

namespace qs::strategy {

// The team frame of one team (see the top of this file).
class TeamFrame {
 public:
  explicit TeamFrame(Team team) : sign_(team == Team::kBlue ? -1.0 : 1.0) {}
  Eigen::Vector2d to_team(const Eigen::Vector2d& p_Field) const { return sign_ * p_Field; }
  Eigen::Vector2d to_field(const Eigen::Vector2d& p_Team) const { return sign_ * p_Team; }
  Pose2 to_team(const Pose2& X_FieldB) const;
  Pose2 to_field(const Pose2& X_TeamB) const { return to_team(X_TeamB); }  // an involution

 private:
  double sign_;
};

// A seeded random source whose sequence depends on nothing but the seed (no
// implementation-defined std distributions), so a run repeats bit for bit everywhere.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next();   // splitmix64
  double uniform();  // [0, 1)
  double uniform(double lo, double hi);
  double normal();  // standard normal (Box-Muller)

 private:
  uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace qs::strategy
