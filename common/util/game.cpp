#include "common/util/game.hpp"

#include <array>
#include <cmath>
#include <cstdio>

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

namespace {
constexpr const char* kDroppedAt = "dropped at (";
}  // namespace

std::string ball_drop_text(const BallDrop& at) {
  char text[64];
  std::snprintf(text, sizeof text, "%s%.2f, %.2f)", kDroppedAt, at.x, at.y);
  return text;
}

std::optional<BallDrop> parse_ball_drop(const std::string& detail) {
  const size_t from = detail.rfind(kDroppedAt);
  if (from == std::string::npos) return std::nullopt;
  BallDrop at;
  char close = 0;
  if (std::sscanf(detail.c_str() + from + std::char_traits<char>::length(kDroppedAt),
                  "%lf , %lf %c", &at.x, &at.y, &close) != 3 ||
      close != ')')
    return std::nullopt;
  if (!std::isfinite(at.x) || !std::isfinite(at.y) || std::hypot(at.x, at.y) > 100)
    return std::nullopt;
  return at;
}

}  // namespace qs
