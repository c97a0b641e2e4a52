#include "services/robot/strategy/roles.hpp"

#include <array>

namespace qs::strategy {

namespace {
constexpr std::array<const char*, kRoleCount> kNames = {"none",     "go_to_ball",  "kicker",
                                                        "defender", "intercept",   "search",
                                                        "withdraw", "interceptor", "goalie"};
}

const char* role_name(Role role) { return kNames.at(static_cast<size_t>(role)); }

std::optional<Role> parse_role(const std::string& name) {
  for (int i = 1; i < kRoleCount; ++i)
    if (name == kNames[i]) return static_cast<Role>(i);
  return std::nullopt;
}

}  // namespace qs::strategy
