// docs/your-team.md, tested as written: each block marked `<!-- tutorial-test: X -->` runs
// with bash from the top of the clone, in a network namespace of its own (so the commands
// need no domain of their own: the match files' default domain meets nothing else), and the
// test checks what the step promises.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "common/testkit/testkit.hpp"
#include "common/util/run_summary.hpp"

using namespace qs;
using namespace std::chrono_literals;

namespace {

// The shell block after the marker of `step`; "" if the page has none.
std::string tutorial_block(const std::string& step) {
  const std::string page = test_support::read_file(test_support::source_path("docs/your-team.md"));
  const std::string marker = "<!-- tutorial-test: " + step + " -->\n```sh\n";
  const size_t start = page.find(marker);
  if (start == std::string::npos) return "";
  const size_t body = start + marker.size();
  return page.substr(body, page.find("```", body) - body);
}

// Runs a step's block (set -e: the first failing command fails it) in a fresh loopback-only
// network namespace when one can be made, else where the test runs.
test_support::RunResult run_step(const std::string& step, std::chrono::seconds timeout) {
  const std::string block = tutorial_block(step);
  EXPECT_FALSE(block.empty()) << "docs/your-team.md has no block for step " << step;
  const testkit::TempDir dir;
  const std::string script = dir.file("step.sh");
  std::ofstream(script) << "set -euo pipefail\n" << block;
  setenv("QS_BUILD_DIR", test_support::binary_dir().c_str(), 1);
  setenv("QS_NO_BUILD", "1", 1);  // the suite runs on a finished build
  const bool netns = test_support::run({"/usr/bin/unshare", "-n", "/bin/true"}, 10s).exit_code == 0;
  if (!netns) return test_support::run({"/bin/bash", script}, timeout);
  return test_support::run({"/usr/bin/unshare", "-n", "/bin/bash", "-c",
                            "ip link set lo up && exec bash \"$0\"", script},
                           timeout);
}

TEST(Tutorial, StepAChangedRulesAreMeasuredByTwoSeries) {
  const auto r = run_step("a", 280s);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("then: interceptor   # changed from withdraw"), std::string::npos) << r.out;
  for (const char* series : {"logs/tutorial/red ", "logs/tutorial/red_support "})
    EXPECT_TRUE(std::regex_search(r.out, std::regex(std::string(series) + " +2 ")))
        << series << " with 2 games in\n"
        << r.out;
}

TEST(Tutorial, StepBTeamLibraryRoleIsPlayed) {
  const auto r = run_step("b", 200s);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const nlohmann::json s =
      util::read_run_summary(test_support::source_path("logs/tutorial/my_team.json"));
  double sweeper = 0;
  for (const auto& robot : s.at("robots"))
    if (robot.at("robot").get<std::string>().rfind("red/", 0) == 0 &&
        robot.at("role_seconds").contains("sweeper"))
      sweeper = std::max(sweeper, robot.at("role_seconds").at("sweeper").get<double>());
  EXPECT_GT(sweeper, 1.0) << s.dump();
  EXPECT_NE(r.out.find("sweeper"), std::string::npos) << r.out;
}

TEST(Tutorial, StepCExternalRobotIsBuiltInstalledAndTested) {
  const auto r = run_step("c", 280s);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("100% tests passed, 0 tests failed out of 1"), std::string::npos) << r.out;
}

}  // namespace
