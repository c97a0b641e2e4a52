#include "tests/integration/harness.hpp"

#include <unistd.h>

#include <fstream>

#include "common/testing/test_domain.hpp"

namespace qs::itest {

std::string write_match(const std::string& name, int red, int blue, double duration, uint64_t seed,
                        const std::string& extra) {
  const std::string path = "/tmp/qs-itest-" + std::to_string(getpid()) + "-" + name + ".yaml";
  std::ofstream out(path);
  out << "name: " << name << "\nduration: " << duration << "\nhalves: 1\nseed: " << seed
      << "\nmode: lockstep\ndomain: " << test_support::test_domain()
      << "\nteams:\n  red:\n    numbers: [";
  for (int i = 1; i <= red; ++i) out << (i > 1 ? ", " : "") << i;
  out << "]\n    program: stand\n  blue:\n    numbers: [";
  for (int i = 1; i <= blue; ++i) out << (i > 1 ? ", " : "") << i;
  out << "]\n    program: stand\n" << extra;
  return path;
}

}  // namespace qs::itest
