// What the viewer needs to know of the match besides the samples: the field to draw, the
// rule names of each team (RobotStatus.rule_weights is indexed by rule), the role names of
// a team library's team (RobotStatus.role) and the tick length. Reads the match file (or
// the match description a recording carries) and the field, rule files and team libraries
// it names, relative to the working folder; once at start.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/model/field_model.hpp"

namespace qs::viewer {

struct MatchContext {
  model::FieldModel field = model::default_field_model();
  std::map<std::string, std::vector<std::string>> rules;  // team name -> rule names
  // team name -> role names, for a team that plays a team library (its roles by name)
  std::map<std::string, std::vector<std::string>> roles;
  double tick_s = 0.01;  // s, one simulator tick
};

// From a match file. Throws (config::ConfigError, std::runtime_error) naming the file and
// what is wrong with it or with a file it names.
MatchContext context_from_match_file(const std::string& path);
// From a recording's match description (YAML text). An empty text gives the defaults; a
// field or rule file the text names that is missing here is left out with one warning line
// on stderr (the recording may come from another machine).
MatchContext context_from_match_text(const std::string& text);

}  // namespace qs::viewer
