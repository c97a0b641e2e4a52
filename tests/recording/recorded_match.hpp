// The recording the recording tests read: one short real match (the launcher with the
// simulator, two red robots and one blue playing their own programs, and the monitor),
// made once per build by the CTest fixture "recorded_match" (recorded_match_test.cpp) and
// only read after that.
#pragma once

#include <string>

#include "common/testing/test_domain.hpp"

namespace qs::rectest {

inline std::string recorded_match_path() {
  return test_support::binary_dir() + "/test-data/recorded_match.db";
}

}  // namespace qs::rectest
