#include "services/viewer/match_context.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/config/match_config.hpp"
#include "common/util/data_dir.hpp"
#include "services/robot/strategy/rule_set.hpp"
#include "services/robot/strategy/strategy.hpp"

namespace qs::viewer {

namespace fs = std::filesystem;

namespace {

// `lenient`: a missing field or rule file is a warning (a recording from elsewhere)
MatchContext context_of(const config::MatchConfig& m, bool lenient) {
  MatchContext c;
  c.tick_s = m.tick;
  const auto usable = [&](const std::string& file) {
    if (file.empty()) return false;
    if (fs::exists(util::resolve_data_path(file)) || !lenient) return true;
    spdlog::warn("quadsoccer-view: '{}' named by the recording is not here; drawn without it",
                 file);
    return false;
  };
  if (usable(m.field)) c.field = model::load_field_model(m.field);
  // rule names as the robots load them (a team library's predicates and roles with them)
  try {
    for (auto& [team, names] : strategy::team_rule_names(m, lenient))
      c.rules[team_name(team)] = names;
  } catch (const config::ConfigError& e) {
    if (!lenient) throw;
    spdlog::warn("quadsoccer-view: rule names left out: {}", e.what());
  }
  for (auto& [team, names] : strategy::team_role_names(m, lenient))
    c.roles[team_name(team)] = names;
  return c;
}

}  // namespace

MatchContext context_from_match_file(const std::string& path) {
  return context_of(config::load_match_config(path), false);
}

MatchContext context_from_match_text(const std::string& text) {
  if (text.empty()) return {};
  // the loader reads files: the text goes to a private temporary one
  char name[] = "/tmp/quadsoccer-view-XXXXXX";
  const int fd = mkstemp(name);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for the match");
  close(fd);
  std::ofstream(name) << text;
  try {
    MatchContext c = context_of(config::load_match_config(name), true);
    fs::remove(name);
    return c;
  } catch (...) {
    fs::remove(name);
    throw;
  }
}

}  // namespace qs::viewer
