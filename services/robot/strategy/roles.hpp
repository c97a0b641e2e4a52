// The eight soccer roles of SPEC 2.5 and their names in rule files.
#pragma once

#include <optional>
#include <string>

namespace qs::strategy {

// Same order and meaning as qs::msg::Role (idl/perception.idl), so an adapter can cast.
enum class Role {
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
constexpr int kRoleCount = 9;

// "go_to_ball", "kicker", ... ("none" for kNone).
const char* role_name(Role role);
// The role of a rule-file name; nullopt for another text ("none" is not a role to pick).
std::optional<Role> parse_role(const std::string& name);

}  // namespace qs::strategy
