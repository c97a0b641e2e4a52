// Where the project's data files (deploy/: matches, fields, robots, rules, calibration,
// experiments, hosts) are found, so that a program runs the same from the source tree, from
// its build tree and installed (`cmake --install`, the Debian package). Reads the environment
// (QUADSOCCER_DATA_DIR), /proc/self/exe and the file system (a few stat calls, once per
// process for the folder, once per lookup for a path); writes nothing.
#pragma once

#include <string>

namespace qs::util {

// The folder that holds deploy/, the first that applies:
//   1. $QUADSOCCER_DATA_DIR, when set and not empty;
//   2. <the executable's folder>/../share/quadsoccer, when it holds deploy/ (installed);
//   3. the source tree, when the executable is one of its build tree's programs;
//   4. "" (none: paths stay relative to the working folder).
// Computed once per process.
const std::string& data_dir();

// The file a default or configured path names. An absolute path, or one that exists relative
// to the working folder, is returned as it is (so a user's own files and a run from the
// source tree behave as they always did); else data_dir()/path when that exists; else `path`
// unchanged (so an error names what the user wrote).
std::string resolve_data_path(const std::string& path);

// The folder of the running executable ("." if /proc/self/exe cannot be read).
std::string executable_dir();

}  // namespace qs::util
