// The game's plain vocabulary: phases and referee event kinds, as the referee and the
// robots' programs use them. The wire forms (qs_msg_GamePhase, qs_msg_RefereeEventKind in
// idl/game.idl) are converted at the process edges (common/dds/convert.hpp), which checks
// that both enumerations list the same values in the same order.
#pragma once

#include <cstdint>

namespace qs {

enum class GamePhase : uint8_t {
  kInitial,  // waiting for the robots
  kKickoff,  // formation in place, play starts at the next tick
  kPlaying,
  kHalftime,
  kFinished,
};

enum class EventKind : uint8_t {
  kGoal,         // team scored; robot is the last toucher if known
  kBallTouched,  // robot touched the ball
  kRobotFallen,
  kRobotReset,  // robot put back on its feet by the referee
  kRobotLost,   // robot process silent; its body went limp
  kRobotJoined,
  kBallReset,  // ball stuck, dropped back at the centre
  kKickoff,
  kHalftime,
  kMatchEnd,
  kCommandRejected,  // a command was clamped or rejected; detail says why
};

}  // namespace qs
