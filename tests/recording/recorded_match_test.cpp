// The CTest fixture "recorded_match": plays an 8 s lockstep match (one half) of two red
// robots against one blue with the launcher (simulator, robots, monitor) and keeps its recording
// for the recording tests (recorded_match.hpp). Checks that the match ended cleanly and that the
// monitor wrote its decoded tables at its clean end, then adds the others with `replay
// --decode` (the recording tests read them). Runs on the test kit (testkit::Match).
#include "tests/recording/recorded_match.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/recording/decoded_tables.hpp"
#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "common/testing/child_process.hpp"
#include "common/testkit/testkit.hpp"

using namespace qs;
using namespace std::chrono_literals;

TEST(RecordedMatch, ALauncherMatchIsRecordedAndDecodedAtItsEnd) {
  const std::string log = rectest::recorded_match_path();
  std::filesystem::create_directories(std::filesystem::path(log).parent_path());
  std::filesystem::remove(log);
  const testkit::TempDir dir;
  // the paper's programs (red learning, blue the fixed model); generous start and tick
  // deadlines, so that a loaded machine cannot make the match fail to start or take another
  // course
  testkit::MatchOptions options;
  options.config = dir.file("match.yaml");
  options.duration = 8;
  options.seed = 7;
  options.log = log;
  std::ofstream(options.config) << "name: recorded\nhalves: 1\ncalibration: auto\nteams:\n"
                                << "  red:\n    numbers: [1, 2]\n    program: learning\n"
                                << "    rules: deploy/rules/red.yaml\n"
                                << "  blue:\n    numbers: [1]\n    program: fixed\n"
                                << "timing:\n  start_timeout_s: 60\n  tick_deadline: 30\n";
  testkit::Match match(options);
  ASSERT_TRUE(match.wait_ready(90s)) << match.output();
  ASSERT_EQ(match.wait(170s), 0) << match.output();
  const nlohmann::json s = match.summary();
  EXPECT_EQ(s["recording"]["complete"], true) << s.dump();
  const testkit::Recording recording(match.recording());
  const auto info = recording.log().match();
  EXPECT_EQ(info.at(recording::log_format::kKeySchemaVersion),
            std::to_string(recording::log_format::kSchemaVersion));
  EXPECT_EQ(info.at(recording::log_format::kKeyDecoded), "3") << match.output();
  // the monitor writes the small tables at its end; `replay --decode` adds the big ones,
  // which the recording tests read
  std::string at_end, in_log;
  for (const auto& t : recording::decoded_tables()) {
    if (recording::in_set(t, recording::TableSet::kAtEnd))
      at_end += (at_end.empty() ? "" : ",") + t.name;
    if (t.in_log) in_log += (in_log.empty() ? "" : ",") + t.name;
  }
  EXPECT_EQ(info.at(recording::log_format::kKeyDecodedTables), at_end);
  const auto decode =
      test_support::run({test_support::bin("quadsoccer-replay"), "--decode", log}, 120s);
  ASSERT_EQ(decode.exit_code, 0) << decode.out;
  EXPECT_EQ(recording::LogReader(log).match().at(recording::log_format::kKeyDecodedTables), in_log);
  // every robot's status in its own partition, about one per 200 ms of the 8 s
  for (const char* p : {"robot/red/1", "robot/red/2", "robot/blue/1"})
    EXPECT_GE(recording.count(topics::kRobotStatus, p), 30u) << p;
}
