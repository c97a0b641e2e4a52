// Helpers of the installed-layout tests (install_test.cpp, package_test.cpp): a short match
// played by an installed front command from an empty working folder, and its checks.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

#include "common/testing/child_process.hpp"
#include "common/testing/test_domain.hpp"

namespace qs::test_support {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// A 1 v 1 match of `seconds` from the front command `quadsoccer` of an installed tree, run in
// `cwd`; its summary.
inline SummaryRun play_installed(const fs::path& front, const fs::path& cwd, int seconds,
                                 const std::string& log) {
  ChildOptions o;
  o.workdir = cwd.string();
  return run_with_summary(
      {front.string(), "match", "--red", "1", "--blue", "1", "--duration", std::to_string(seconds),
       "--domain", std::to_string(test_domain()), "--log", log},
      120s, o);
}

inline void expect_played(const SummaryRun& r, const std::string& log) {
  EXPECT_EQ(r.result.exit_code, 0) << r.result.out;
  ASSERT_TRUE(r.summary.is_object()) << r.result.out;
  EXPECT_EQ(r.summary.value("exit_code", -1), 0) << r.summary.dump();
  EXPECT_TRUE(fs::exists(log)) << "no recording at " << log;
}

// A fresh prefix, an empty working folder (no deploy/ next to the programs' users) and a
// folder for outputs; no data folder from the environment.
class Installed : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("QUADSOCCER_DATA_DIR"); }
  TempDir prefix_, cwd_, out_;
};

}  // namespace qs::test_support
