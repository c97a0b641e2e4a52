// The launcher's log level reaches every process it starts: with --quiet neither it nor its
// children print info lines (the match's results still come on stdout), with --verbose the
// launcher and its children add their debug lines to the info ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

qs::test_support::RunResult play(const std::string& level, const SummaryFile& summary) {
  const std::string match = write_match("levels" + level, 1, 0, 1, 3);
  return qs::test_support::run(
      summary.with({bin("quadsoccer-launch"), "--config", match, "--no-log", level}), 120s,
      qs::test_support::ChildOptions::stderr_apart());
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(LogLevel, QuietSilencesInfoLinesOfTheLauncherAndItsChildren) {
  const SummaryFile summary;
  const auto r = play("--quiet", summary);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "final: red 0 : 0 blue")) << r.out;  // the results: stdout
  EXPECT_FALSE(has(r.err, "quadsoccer match '")) << r.err;    // the launcher's first line
  EXPECT_FALSE(has(r.err, "every process ready")) << r.err;
  EXPECT_FALSE(has(r.err, "[sim] sim: 1 robots")) << r.err;  // the children's info lines
  EXPECT_FALSE(has(r.err, "joined (lockstep)")) << r.err;
  EXPECT_FALSE(has(r.err, "t    ")) << r.err;  // no progress line
  // nor the children's end-of-run figures, which the launcher still reads
  EXPECT_FALSE(has(r.err, "[sim] sim: finished")) << r.err;
  EXPECT_FALSE(hash_trail(summary.read()).empty()) << summary.read().dump();
}

TEST(LogLevel, VerboseAddsDebugLinesOfTheLauncherAndItsChildren) {
  const SummaryFile summary;
  const auto r = play("--verbose", summary);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(has(r.out, "final: red 0 : 0 blue")) << r.out;
  // the info lines, as without a flag
  EXPECT_TRUE(has(r.err, "quadsoccer match '")) << r.err;
  EXPECT_TRUE(has(r.err, "[sim] sim: 1 robots")) << r.err;
  EXPECT_TRUE(has(r.err, "[red/1] robot/red/1: joined (lockstep)")) << r.err;
  // and the debug ones: the launcher's, which start the children with --verbose
  EXPECT_TRUE(has(r.err, "quadsoccer match: starting ")) << r.err;
  EXPECT_TRUE(has(r.err, "quadsoccer-sim --match ")) << r.err;
  EXPECT_TRUE(has(r.err, "[sim] sim: every robot matched")) << r.err;
  EXPECT_TRUE(has(r.err, "[red/1] robot/red/1: first game state")) << r.err;
  EXPECT_TRUE(has(r.err, "[sim] sim: hash trail digest 0x")) << r.err;
}

TEST(LogLevel, QuietAndVerboseTogetherAreABadFlag) {
  const auto r = qs::test_support::run({bin("quadsoccer-launch"), "--quiet", "--verbose"}, 20s,
                                       qs::test_support::ChildOptions::stderr_apart());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("quadsoccer match: ", 0), 0u) << r.err;
}
