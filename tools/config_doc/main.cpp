// quadsoccer-config-doc: prints docs/config.md, the reference page of every configuration
// key, made from the schemas of every file kind. Reads nothing; writes the page to stdout.
//   build/bin/quadsoccer-config-doc > docs/config.md
// Takes no arguments but --help, --quiet and --verbose; another is one line, exit 2.
#include <iostream>

#include "common/util/cli.hpp"
#include "tools/config_doc/config_page.hpp"

int main(int argc, char** argv) {
  CLI::App app{"quadsoccer-config-doc: prints docs/config.md, every key of every file kind"};
  if (const auto rc = qs::util::parse_flags(app, argc, argv, "quadsoccer-config-doc")) return *rc;
  std::cout << qs::config::config_reference_page();
  return 0;
}
