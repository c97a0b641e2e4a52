// The log lines of every program (spdlog): one logger writing to stderr, each line's text
// exactly as the program gives it (no time stamp or level tag: the launcher, the tests and
// people read the lines as they always were), filtered by level. stdout stays for a
// program's output (its JSON, tables, end-of-run figures). Every program's flags get
// `--quiet` (warnings and errors only) and `--verbose` (debug lines too) through
// util::parse_flags, which sets the level once per main; a program that starts others
// passes its choice on with child_log_flags(). Before parse_flags the level is info.
// Reads and writes nothing but stderr; costs a level check per line below the level and
// one formatted write (flushed) per line above it.
#pragma once

#include <spdlog/spdlog.h>

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace qs::util {

enum class LogLevel { kQuiet, kNormal, kVerbose };

// Adds --quiet and --verbose to `app` (mutually exclusive), bound to a process-wide choice.
void add_log_flags(CLI::App& app);
// Installs the stderr logger at the level the flags chose (info if neither); idempotent.
void setup_log();
void setup_log(LogLevel level);
LogLevel log_level();
// {"--quiet"}, {"--verbose"} or {}: the flag that gives a child program the same level.
std::vector<std::string> child_log_flags();

}  // namespace qs::util
