#include "common/util/log.hpp"

#include <spdlog/sinks/stdout_sinks.h>

#include <CLI/CLI.hpp>
#include <memory>

namespace qs::util {

namespace {

struct Choice {
  bool quiet = false;
  bool verbose = false;
};

Choice& choice() {
  static Choice c;
  return c;
}

LogLevel& current() {
  static LogLevel level = LogLevel::kNormal;
  return level;
}

spdlog::level::level_enum spdlog_level(LogLevel level) {
  switch (level) {
    case LogLevel::kQuiet:
      return spdlog::level::warn;
    case LogLevel::kVerbose:
      return spdlog::level::debug;
    case LogLevel::kNormal:
      break;
  }
  return spdlog::level::info;
}

// The default logger, made once: stderr, the bare text of each line, flushed at once (the
// launcher relays lines as they come).
void install_logger() {
  static const bool done = [] {
    auto logger =
        std::make_shared<spdlog::logger>("qs", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    logger->set_pattern("%v");
    logger->flush_on(spdlog::level::trace);
    spdlog::set_default_logger(logger);
    return true;
  }();
  (void)done;
}

}  // namespace

void add_log_flags(CLI::App& app) {
  if (app.get_option_no_throw("--quiet")) return;
  CLI::Option* quiet =
      app.add_flag("--quiet", choice().quiet, "log only warnings and errors (stderr)");
  CLI::Option* verbose =
      app.add_flag("--verbose", choice().verbose, "log debug lines too (stderr)");
  quiet->excludes(verbose);
}

void setup_log() {
  setup_log(choice().quiet     ? LogLevel::kQuiet
            : choice().verbose ? LogLevel::kVerbose
                               : LogLevel::kNormal);
}

void setup_log(LogLevel level) {
  install_logger();
  current() = level;
  spdlog::set_level(spdlog_level(level));
}

LogLevel log_level() { return current(); }

std::vector<std::string> child_log_flags() {
  switch (current()) {
    case LogLevel::kQuiet:
      return {"--quiet"};
    case LogLevel::kVerbose:
      return {"--verbose"};
    case LogLevel::kNormal:
      break;
  }
  return {};
}

}  // namespace qs::util
