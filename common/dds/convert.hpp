// Conversions between the plain vocabulary the modules use (common/util/robot_id.hpp,
// game.hpp) and the IDL types on the wire. Only process edges (bridges, nodes, the
// monitor) include this.
#pragma once

#include "common.h"
#include "common/util/game.hpp"
#include "common/util/robot_id.hpp"
#include "game.h"
#include "perception.h"

namespace qs::dds {

static_assert(static_cast<int>(Team::kRed) == qs_msg_TEAM_RED);
static_assert(static_cast<int>(Team::kBlue) == qs_msg_TEAM_BLUE);

static_assert(static_cast<int>(GamePhase::kInitial) == qs_msg_PHASE_INITIAL);
static_assert(static_cast<int>(GamePhase::kKickoff) == qs_msg_PHASE_KICKOFF);
static_assert(static_cast<int>(GamePhase::kPlaying) == qs_msg_PHASE_PLAYING);
static_assert(static_cast<int>(GamePhase::kHalftime) == qs_msg_PHASE_HALFTIME);
static_assert(static_cast<int>(GamePhase::kFinished) == qs_msg_PHASE_FINISHED);
static_assert(static_cast<int>(EventKind::kGoal) == qs_msg_EVENT_GOAL);
static_assert(static_cast<int>(EventKind::kBallTouched) == qs_msg_EVENT_BALL_TOUCHED);
static_assert(static_cast<int>(EventKind::kRobotFallen) == qs_msg_EVENT_ROBOT_FALLEN);
static_assert(static_cast<int>(EventKind::kRobotReset) == qs_msg_EVENT_ROBOT_RESET);
static_assert(static_cast<int>(EventKind::kRobotLost) == qs_msg_EVENT_ROBOT_LOST);
static_assert(static_cast<int>(EventKind::kRobotJoined) == qs_msg_EVENT_ROBOT_JOINED);
static_assert(static_cast<int>(EventKind::kBallReset) == qs_msg_EVENT_BALL_RESET);
static_assert(static_cast<int>(EventKind::kKickoff) == qs_msg_EVENT_KICKOFF);
static_assert(static_cast<int>(EventKind::kHalftime) == qs_msg_EVENT_HALFTIME);
static_assert(static_cast<int>(EventKind::kMatchEnd) == qs_msg_EVENT_MATCH_END);
static_assert(static_cast<int>(EventKind::kCommandRejected) == qs_msg_EVENT_COMMAND_REJECTED);

static_assert(static_cast<int>(Role::kNone) == qs_msg_ROLE_NONE);
static_assert(static_cast<int>(Role::kGoToBall) == qs_msg_ROLE_GO_TO_BALL);
static_assert(static_cast<int>(Role::kKicker) == qs_msg_ROLE_KICKER);
static_assert(static_cast<int>(Role::kDefender) == qs_msg_ROLE_DEFENDER);
static_assert(static_cast<int>(Role::kIntercept) == qs_msg_ROLE_INTERCEPT);
static_assert(static_cast<int>(Role::kSearch) == qs_msg_ROLE_SEARCH);
static_assert(static_cast<int>(Role::kWithdraw) == qs_msg_ROLE_WITHDRAW);
static_assert(static_cast<int>(Role::kInterceptor) == qs_msg_ROLE_INTERCEPTOR);
static_assert(static_cast<int>(Role::kGoalie) == qs_msg_ROLE_GOALIE);
static_assert(kRoleCount == qs_msg_ROLE_GOALIE + 1);
static_assert(kRoleCount == qs_msg_ROLE_TEAM_1 && kMaxRoles == qs_msg_ROLE_TEAM_7 + 1);

inline qs_msg_GamePhase to_msg(GamePhase p) { return static_cast<qs_msg_GamePhase>(p); }
inline qs_msg_RefereeEventKind to_msg(EventKind k) {
  return static_cast<qs_msg_RefereeEventKind>(k);
}
inline qs_msg_Role to_msg(Role r) { return static_cast<qs_msg_Role>(r); }
inline bool valid_role(qs_msg_Role r) { return r >= qs_msg_ROLE_NONE && r <= qs_msg_ROLE_TEAM_7; }
inline Role from_msg(qs_msg_Role r) { return static_cast<Role>(r); }
// Wire values outside the enumerations (a rogue sample) must be refused before converting.
inline bool valid_phase(qs_msg_GamePhase p) {
  return p >= qs_msg_PHASE_INITIAL && p <= qs_msg_PHASE_FINISHED;
}
inline bool valid_kind(qs_msg_RefereeEventKind k) {
  return k >= qs_msg_EVENT_GOAL && k <= qs_msg_EVENT_COMMAND_REJECTED;
}
inline GamePhase from_msg(qs_msg_GamePhase p) { return static_cast<GamePhase>(p); }
inline EventKind from_msg(qs_msg_RefereeEventKind k) { return static_cast<EventKind>(k); }

inline qs_msg_Team to_msg(Team team) { return static_cast<qs_msg_Team>(team); }
// A team from the wire; an out-of-range value (a rogue sample) reads as blue, which callers
// that must refuse such samples check with valid_team first.
inline Team from_msg(qs_msg_Team team) {
  return team == qs_msg_TEAM_RED ? Team::kRed : Team::kBlue;
}
inline bool valid_team(qs_msg_Team team) {
  return team == qs_msg_TEAM_RED || team == qs_msg_TEAM_BLUE;
}

inline qs_msg_RobotId to_msg(const RobotKey& key) {
  qs_msg_RobotId id;
  id.team = to_msg(key.team);
  id.number = static_cast<uint8_t>(key.number);
  return id;
}
inline RobotKey from_msg(const qs_msg_RobotId& id) {
  return RobotKey{from_msg(id.team), id.number};
}
// True when a sample's robot id names exactly this robot (a rogue team value names none).
inline bool names(const qs_msg_RobotId& id, const RobotKey& key) {
  return id.team == to_msg(key.team) && id.number == key.number;
}

}  // namespace qs::dds
