// KickoffFormation: where each robot stands for a kick-off.
//
// Reads: the field's length and width, how many robots each team has (1..11) and which
// team kicks off. Parameters: FormationParams. Provides: a standing pose per robot, in the
// field frame, deterministic (the same inputs give the same poses, bit for bit).
//
// Each team stands in its own half (red at x < 0, blue at x > 0), facing the centre of
// the goal it attacks. Slots, in ascending robot number:
//   0  goalie: on the goal's centre line, wall_margin in front of its goal line;
//   1  forward: on the halfway axis (y = 0) just outside the centre circle, its body not
//      inside it (centre at circle radius + robot radius); the defending team's forward
//      stands defender_gap further back;
//   2+ the others, spread: each in turn takes the free spot of the own half farthest from
//      the robots already placed (walls and the halfway line count as a robot mirrored
//      min_spacing / 2 beyond them), never closer to the centre spot than the forward.
// A team of one keeps its forward when kicking off and its goalie otherwise. Blue's
// formation is red's turned by half a turn about the centre spot.
//
// Every pose is inside the field by wall_margin and at least min_spacing from every other
// robot of both teams; a field too small for that throws std::invalid_argument.
#pragma once

#include <map>
#include <vector>

#include "common/model/field_model.hpp"
#include "common/util/robot_id.hpp"
#include "sim/referee/referee_actions.hpp"

namespace qs::referee {

struct FormationParams {
  double centre_circle_radius = 0.25;  // m, kept free of robot bodies at kick-off
  double robot_radius = 0.10;          // m, a robot's footprint (trunk and head) from its centre
  double min_spacing = 0.30;           // m, between any two robot centres
  double wall_margin = 0.15;           // m, from a robot centre to the carpet edge
  double defender_gap = 0.15;          // m, the defending forward's extra distance to the circle
  double grid_step = 0.025;            // m, resolution of the spreading search
};

class KickoffFormation {
 public:
  KickoffFormation(double length, double width, FormationParams params = {});
  explicit KickoffFormation(const model::FieldModel& field, FormationParams params = {});

  // Poses of slots 0 .. count-1 of `team`. Throws std::invalid_argument unless
  // 1 <= count <= kMaxRobotNumber and the team fits with min_spacing.
  std::vector<Pose2> team_poses(Team team, int count, bool kicking) const;
  // Every robot's pose: within each team, robots by ascending number take slots 0, 1, ...
  std::map<RobotKey, Pose2> place(const std::vector<RobotKey>& robots, Team kicking) const;

  const FormationParams& params() const { return params_; }

 private:
  double length_;
  double width_;
  FormationParams params_;
};

}  // namespace qs::referee
