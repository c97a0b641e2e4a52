// Finds and loads a team library (team_api.hpp) by the name a match file gives it.
//
// `teams.<colour>.library: NAME` is looked up, in this order:
//   1. a team compiled into the program with QS_STATIC_TEAM(NAME, ...);
//   2. NAME itself when it contains a '/' (a path to the .so, relative to the working folder);
//   3. lib<NAME>.so in each folder of the environment variable QS_TEAM_PATH (':'-separated);
//   4. lib<NAME>.so in <the program's folder>/../lib/quadsoccer/teams (build/lib/... in the
//      build tree, <prefix>/lib/quadsoccer/teams once installed).
// Reads: the library file (dlopen; it stays loaded for the life of the process).
// Errors: one line naming the library: not found (with the folders searched), not a
//         team library, built against another team API (its fingerprint), or a role or
//         predicate it registers that is refused; config::ConfigError.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "services/robot/strategy/team_api.hpp"

namespace qs::strategy {

// The folders searched for lib<name>.so (3 and 4 above), in order.
std::vector<std::string> team_search_path();
// Loads a team library; "" gives nullptr (no library). Throws config::ConfigError.
std::shared_ptr<const TeamRegistry> load_team_library(const std::string& name);

}  // namespace qs::strategy
