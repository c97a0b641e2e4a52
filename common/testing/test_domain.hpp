// Test support: a DDS domain id no other test process on this host holds.
#pragma once

#include <cstdint>
#include <string>

namespace qs::test_support {

// Reserves a free domain id (1..kMaxDomainId) for the life of the process with an
// advisory lock file under /tmp; every call in one process returns the same id.
uint32_t test_domain();
// Reserves one more free domain id, different from test_domain() and from every earlier
// call's, for tests that run several matches side by side.
uint32_t another_test_domain();

// The project's source and build directories, from the environment CTest sets.
std::string source_dir();
std::string binary_dir();

}  // namespace qs::test_support
