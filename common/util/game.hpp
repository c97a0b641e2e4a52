// The game's plain vocabulary: phases, referee event kinds and the soccer roles, as the
// referee, the robots' programs and the recording tools use them. The wire forms
// (qs_msg_GamePhase, qs_msg_RefereeEventKind in idl/game.idl, qs_msg_Role in
// idl/perception.idl) are converted at the process edges (common/dds/convert.hpp), which
// checks that both enumerations list the same values in the same order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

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
  kBallReset,  // ball stuck (dropped at a neutral spot) or its state lost
  kKickoff,
  kHalftime,
  kMatchEnd,
  kCommandRejected,  // a command was clamped or rejected; detail says why
};

// The eight soccer roles of the paper (docs/paper.md) (and kNone), in the order of qs_msg_Role.
enum class Role : uint8_t {
  kNone,         // no decision yet, or the fixed model's "wait"
  kGoToBall,     // go to the ball and kick it, whichever way the robot faces
  kKicker,       // bring the ball toward the opponent goal and kick it there
  kDefender,     // clear the ball out of our half; otherwise hold a defensive spot
  kIntercept,    // go at the ball carrier: get between it and the ball
  kSearch,       // look for the ball when its position is stale
  kWithdraw,     // walk back to the robot's initial (kick-off) position
  kInterceptor,  // follow the ball carrier at a distance, on the line of a pass
  kGoalie,       // keep the own goal line, clear a close ball
};
constexpr int kRoleCount = 9;  // the built-in roles, kNone included
// A team library (services/robot/strategy/team_api.hpp) adds up to kMaxTeamRoles roles of
// its own: they take the values kRoleCount, kRoleCount + 1, ... in the order it registers
// them (qs_msg_ROLE_TEAM_1 ...), so the built-in values and a default match stay as they
// were. Their names are the library's (strategy::TeamRegistry::role_name).
constexpr int kMaxTeamRoles = 7;
constexpr int kMaxRoles = kRoleCount + kMaxTeamRoles;  // RobotStatus.role_seconds holds 16
inline bool is_team_role(Role role) { return static_cast<int>(role) >= kRoleCount; }
inline Role team_role(int k) { return static_cast<Role>(kRoleCount + k); }  // k from 0

// The one spelling of the roles, in rule files, logs and summaries: "go_to_ball",
// "kicker", ... ("none" for kNone); a team library's role without its library: "team_1" ...
const char* role_name(Role role);
// The name of a role index (a qs_msg_Role value, an index into role_seconds); "team_1" ...
// for a team library's role; "?" out of range.
const char* role_name(size_t role);
// The role of a rule-file name; nullopt for another text ("none" is not a role to pick).
std::optional<Role> parse_role(const std::string& name);

// Where the referee put the ball, as the detail of a BALL_RESET event ends: "dropped at
// (x, y)", m in the field frame, two decimals. The robots read it back (the referee's
// announcement on the game partition, as a human referee points at the spot).
struct BallDrop {
  double x = 0, y = 0;  // m, field frame
};
std::string ball_drop_text(const BallDrop& at);
// The spot named in an event's detail; nullopt when the detail names none, or names one
// that is not a finite point within 100 m of the centre (a sample from the network).
std::optional<BallDrop> parse_ball_drop(const std::string& detail);

}  // namespace qs
