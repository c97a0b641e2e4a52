#include "common/testing/test_domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>

#include "common/dds/dds.hpp"

namespace qs::test_support {

namespace {
// Takes the first free id from a start derived from the pid; the lock file stays open
// (held) until the process exits.
uint32_t reserve_domain(uint32_t offset) {
  const uint32_t span = qs::dds::kMaxDomainId - 10;
  const uint32_t start = (static_cast<uint32_t>(getpid()) + offset) % span;
  for (uint32_t i = 0; i < span; ++i) {
    const uint32_t d = 10 + (start + i) % span;  // 0..9 stay free for users
    const std::string path = "/tmp/quadsoccer-domain-" + std::to_string(d) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return d;
    close(fd);
  }
  throw std::runtime_error("no free DDS domain id for the test");
}
}  // namespace

uint32_t test_domain() {
  static const uint32_t id = reserve_domain(0);
  return id;
}

uint32_t another_test_domain() {
  test_domain();  // the first id is always test_domain()'s
  static uint32_t calls = 0;
  return reserve_domain(++calls);
}

static std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

// CTest sets the environment; the configured paths are the fallback when a test binary
// runs by hand.
std::string source_dir() { return env_or("QS_SOURCE_DIR", QS_DEFAULT_SOURCE_DIR); }
std::string binary_dir() { return env_or("QS_BINARY_DIR", QS_DEFAULT_BINARY_DIR); }

}  // namespace qs::test_support
