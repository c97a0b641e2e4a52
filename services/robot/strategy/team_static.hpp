// The teams compiled into the program (QS_STATIC_TEAM), by name. Internal to the loader.
#pragma once

#include <map>
#include <string>

#include "services/robot/strategy/team_api.hpp"

namespace qs::strategy {

// Filled by StaticTeam objects during static initialisation; read by load_team_library.
inline std::map<std::string, TeamRegisterFn>& static_teams() {
  static std::map<std::string, TeamRegisterFn> teams;
  return teams;
}

}  // namespace qs::strategy
