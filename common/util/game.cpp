#include "common/util/game.hpp"

#include <array>

namespace qs {

namespace {
constexpr std::array<const char*, kRoleCount> kRoleNames = {"none",     "go_to_ball",  "kicker",
                                                            "defender", "intercept",   "search",
                                                            "withdraw", "interceptor", "goalie"};
constexpr std::array<const char*, kMaxTeamRoles> kTeamRoleNames = {
    "team_1", "team_2", "team_3", "team_4", "team_5", "team_6", "team_7"};
}  // namespace

const char* role_name(Role role) { return role_name(static_cast<size_t>(role)); }

const char* role_name(size_t role) {
  if (role < kRoleNames.size()) return kRoleNames[role];
  if (role < static_cast<size_t>(kMaxRoles)) return kTeamRoleNames[role - kRoleNames.size()];
  return "?";
}

std::optional<Role> parse_role(const std::string& name) {
  for (int i = 1; i < kRoleCount; ++i)
    if (name == kRoleNames[i]) return static_cast<Role>(i);
  return std::nullopt;
}

}  // namespace qs
