// Everything the launcher can check before it starts a process, with the loaders the
// processes themselves use (no parsing of its own): the match's value ranges, the field,
// the robot model, the vision calibration, each learning team's rule file and each
// learning robot's saved weights, a writable log path and weights folder, and the
// programs it will start. Reads those files once (a few KB each, well under 1 s); writes
// and removes one probe file in the log's and the weights' folder.
#pragma once

#include <string>

#include "common/config/match_config.hpp"

namespace qs::launcher {

// Throws config::ConfigError (or the loaders' one-line errors) naming the file and what is
// wrong; `bin_dir` holds the programs to start, `with_monitor` whether one is started.
void preflight(const config::MatchConfig& match, const std::string& bin_dir, bool with_monitor);

// --secure DIR: throws dds::SecurityConfigError unless DIR holds the identity of every
// process the match starts (sim, launcher, each robot, the monitor and the viewer if started).
void check_identities(const config::MatchConfig& match, const std::string& dir, bool with_monitor,
                      bool with_viewer);

}  // namespace qs::launcher
