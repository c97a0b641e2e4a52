// quadsoccer-config-doc: prints docs/config.md, the reference page of every configuration
// key, made from the schemas of every file kind. Reads nothing; writes the page to stdout.
//   build/bin/quadsoccer-config-doc > docs/config.md
#include <iostream>

#include "tools/config_doc/config_page.hpp"

int main(int argc, char**) {
  if (argc > 1) {
    std::cerr << "quadsoccer-config-doc: takes no arguments (prints docs/config.md)\n";
    return 2;
  }
  std::cout << qs::config::config_reference_page();
  return 0;
}
