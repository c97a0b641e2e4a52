// What the referee asks of the world after a tick: events to publish, bodies to move,
// robots to make limp or revive. Field frame, SI units. Maps 1:1 onto idl/game.idl.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/util/game.hpp"
#include "common/util/pose2.hpp"
#include "common/util/robot_id.hpp"

namespace qs::referee {

// One qs_msg_RefereeEvent. `team` means, by kind:
//   GOAL: the scoring team; KICKOFF: the kicking team; HALFTIME: the team kicking off the
//   next half; MATCH_END: the winner (red on a draw, detail says "draw");
//   BALL_RESET: the last toucher's team (red if nobody touched); robot events: the robot's.
struct RefereeEvent {
  uint64_t seq = 0;  // 1, 2, ... over the match
  EventKind kind = EventKind::kKickoff;
  uint32_t tick = 0;
  double time = 0.0;        // s, simulated since start (WorldSnapshot::time)
  double match_time = 0.0;  // s, playing time (GameState.match_time)
  Team team = Team::kRed;
  std::optional<RobotKey> robot;  // GOAL: the last toucher if known; robot events: the robot
  std::string detail;             // at most kMaxEventDetail characters, for people
};

constexpr std::size_t kMaxEventDetail = 128;  // string<128> in game.idl

// The ball put at `position` (its centre, m, field frame) with zero linear and angular
// velocity.
struct BallPlacement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct RefereeActions {
  std::vector<RefereeEvent> events;            // in the order they happened
  std::optional<BallPlacement> ball;           // move the ball before the next step
  std::map<RobotKey, Pose2> robot_placements;  // X_FieldRobot: move these robots, standing
  std::vector<RobotKey> make_limp;             // lost: servos off until revived
  std::vector<RobotKey> revive;                // joined (again): servos on

  bool empty() const {
    return events.empty() && !ball && robot_placements.empty() && make_limp.empty() &&
           revive.empty();
  }
};

}  // namespace qs::referee
