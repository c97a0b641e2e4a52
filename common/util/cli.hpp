// One way for every program to read its flags (CLI11): `--help` lists every flag with its
// default and exits 0; a bad or missing flag is one line on stderr that names the tool and
// ends in "(see --help)", and the program exits 2. Every program gets `--quiet` and
// `--verbose` here, which set the level of its log lines (log.hpp). Costs nothing after
// parsing.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>

#include "common/util/log.hpp"

namespace qs::util {

constexpr int kBadFlags = 2;  // the exit code of a bad command line, in every tool

// Parses argv into `app`'s options. std::nullopt: go on; otherwise the exit code to return
// at once (0 after --help, kBadFlags after a bad flag). Call after every option is added:
// the defaults shown by --help are the bound variables' values at this call.
inline std::optional<int> parse_flags(CLI::App& app, int argc, char** argv,
                                      const std::string& tool) {
  add_log_flags(app);
  for (CLI::Option* o : app.get_options())
    if (o->get_expected_min() > 0 && o->get_default_str().empty()) o->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << tool << ": " << e.what() << " (see --help)\n";
    return kBadFlags;
  }
  setup_log();
  return std::nullopt;
}

}  // namespace qs::util
