// A team library built against another team API (its fingerprint is 1): the loader must
// refuse it (team_api_test).
#include <cstdint>

namespace qs::strategy {
class TeamRegistry;
}

extern "C" uint64_t qs_team_abi() { return 1; }
extern "C" void qs_team_register(qs::strategy::TeamRegistry&) {}
