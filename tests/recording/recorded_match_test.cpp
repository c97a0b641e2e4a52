// The CTest fixture "recorded_match": plays an 8 s lockstep match (one half) of two red
// robots against one blue with the launcher (simulator, robots, monitor) and keeps its recording
// for the recording tests (recorded_match.hpp). Checks that the match ended cleanly and that the
// monitor wrote its decoded tables at its clean end, then adds the others with `replay
// --decode` (the recording tests read them). Runs on the test kit (testkit::Match).
#include "tests/recording/recorded_match.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "common/dds/cdr.hpp"
#include "common/dds/types.hpp"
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

  // The camera frames: the monitor received from the simulator's record partitions only the
  // frames it keeps (1 in monitor.camera_every, 15), none of the robots' own, and the
  // recording holds the frames a monitor decimating every frame kept: per robot frames 1, 16,
  // 31, ... without a hole, under the robot's partition and the simulator's name.
  nlohmann::json monitor;
  for (const auto& p : s["processes"])
    if (p["kind"] == "monitor") monitor = p["summary"];
  ASSERT_TRUE(monitor.is_object()) << s.dump();
  const auto& frames = monitor["topics"][topics::kCameraFrame];
  EXPECT_EQ(frames["received"], frames["written"]) << frames.dump();
  EXPECT_GT(frames["written"].get<int64_t>(), 10) << frames.dump();
  // the frames between the kept ones, counted from their numbers: 14 per kept frame, but for
  // the first (nothing before it is counted)
  EXPECT_EQ(frames["skipped"].get<int64_t>(), 14 * (frames["written"].get<int64_t>() - 3))
      << frames.dump();
  EXPECT_EQ(monitor["losses"]["total"], 0) << monitor.dump();
  const recording::LogReader reader(log);
  std::map<int64_t, std::pair<std::string, std::string>> stream;
  for (const auto& st : reader.streams()) stream[st.id] = {st.partition, st.writer};
  std::map<std::string, std::vector<uint32_t>> numbers;
  reader.for_each_of({topics::kCameraFrame}, [&](const recording::LoggedSample& x) {
    dds::Decoded<qs_msg_CameraFrame> f;
    EXPECT_TRUE(f.decode(x.cdr, x.size));
    EXPECT_EQ(stream.at(x.stream).second, "sim");
    numbers[stream.at(x.stream).first].push_back(f->frame);
    return true;
  });
  ASSERT_EQ(numbers.size(), 3u);
  for (const auto& [partition, got] : numbers) {
    std::vector<uint32_t> want;
    for (uint32_t n = 1; want.size() < got.size(); n += 15) want.push_back(n);
    EXPECT_EQ(got, want) << partition;
    EXPECT_GE(got.size(), 7u) << partition;  // 15 frames/s, 8 s of play
  }
}
