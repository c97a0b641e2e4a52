// The CTest fixture "recorded_match": plays an 8 s lockstep match (one half) of two red
// robots against one blue with the launcher (simulator, robots, monitor) and keeps its recording
// for the recording tests (recorded_match.hpp). Checks that the match ended cleanly and that the
// monitor wrote the decoded tables at its clean end.
#include "tests/recording/recorded_match.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "common/testing/child_process.hpp"

using namespace qs;
using namespace std::chrono_literals;

TEST(RecordedMatch, ALauncherMatchIsRecordedAndDecodedAtItsEnd) {
  const std::string log = rectest::recorded_match_path();
  std::filesystem::create_directories(std::filesystem::path(log).parent_path());
  std::filesystem::remove(log);
  const test_support::TempDir dir;
  // the paper's programs (red learning, blue the fixed model); generous start and tick
  // deadlines, so that a loaded machine cannot make the match fail to start or take another
  // course
  const std::string match_file = dir.file("match.yaml");
  std::ofstream(match_file) << "name: recorded\nduration: 8\nhalves: 1\nseed: 7\n"
                            << "domain: " << test_support::test_domain() << "\n"
                            << "calibration: auto\nteams:\n"
                            << "  red:\n    numbers: [1, 2]\n    program: learning\n"
                            << "    rules: deploy/rules/red.yaml\n"
                            << "  blue:\n    numbers: [1]\n    program: fixed\n"
                            << "learning:\n  weights_dir: \"" << dir.file("weights") << "\"\n"
                            << "timing:\n  start_timeout_s: 60\n  tick_deadline: 30\n";
  const test_support::SummaryFile summary;
  test_support::ChildProcess launch("launch", summary.with({test_support::bin("quadsoccer-launch"),
                                                            "--config", match_file, "--log", log}));
  ASSERT_EQ(launch.wait(170s), 0) << launch.output();
  const nlohmann::json s = summary.read();
  EXPECT_EQ(s["recording"]["complete"], true) << s.dump();
  const auto match = recording::LogReader(log).match();
  EXPECT_EQ(match.at(recording::log_format::kKeySchemaVersion),
            std::to_string(recording::log_format::kSchemaVersion));
  EXPECT_EQ(match.at(recording::log_format::kKeyDecoded), "3") << launch.output();
}
