#include "common/util/game.hpp"

#include <array>

namespace qs {

namespace {
constexpr std::array<const char*, kRoleCount> kRoleNames = {"none",     "go_to_ball",  "kicker",
                                                            "defender", "intercept",   "search",
                                                            "withdraw", "interceptor", "goalie"};
}

const char* role_name(Role role) { return kRoleNames.at(static_cast<size_t>(role)); }

const char* role_name(size_t role) { return role < kRoleNames.size() ? kRoleNames[role] : "?"; }

std::optional<Role> parse_role(const std::string& name) {
  for (int i = 1; i < kRoleCount; ++i)
    if (name == kRoleNames[i]) return static_cast<Role>(i);
  return std::nullopt;
}

}  // namespace qs
