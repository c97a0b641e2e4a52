// A match started process by process, by the commands docs/processes.md shows (the way
// several hosts run it): the test reads them from the page, between its by-hand markers,
// and runs exactly those through ./quadsoccer on its own domain and recording, then checks
// that the match was played (both robots in it to the end) and recorded completely.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/dds/cdr.hpp"
#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "common/recording/match_summary.hpp"
#include "common/testing/test_domain.hpp"
#include "tests/integration/harness.hpp"

using namespace qs;
using namespace qs::itest;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// The commands of the page's by-hand block, one per line.
std::vector<std::string> documented_commands() {
  std::ifstream in(source_path("docs/processes.md"));
  std::vector<std::string> out;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find("<!-- by-hand: begin -->") != std::string::npos) inside = true;
    if (line.find("<!-- by-hand: end -->") != std::string::npos) inside = false;
    if (inside && line.rfind("./quadsoccer ", 0) == 0) out.push_back(line);
  }
  return out;
}

// One documented line as argv: through ./quadsoccer (this build, no rebuild), with the
// test's domain and recording in place of the page's.
std::vector<std::string> argv_of(const std::string& line, const std::string& log) {
  const fs::path build = fs::path(bin("quadsoccer-sim")).parent_path().parent_path();
  std::vector<std::string> argv = {"/usr/bin/env", "QS_NO_BUILD=1",
                                   "QS_BUILD_DIR=" + build.string()};
  std::istringstream words(line);
  std::string prev;
  for (std::string w; words >> w; prev = w) {
    if (w == "./quadsoccer") w = source_path("quadsoccer");
    if (prev == "--domain") w = std::to_string(test_support::test_domain());
    if (prev == "--log") w = log;
    argv.push_back(w);
  }
  return argv;
}

// What a program printed on stdout, parsed (null when it is not one JSON value).
nlohmann::json json_of(const std::vector<std::string>& argv) {
  const test_support::RunResult r =
      test_support::run(argv, 60s, {.merge_stderr = false, .workdir = ""});
  EXPECT_EQ(r.exit_code, 0) << argv[0] << ": " << r.err;
  return nlohmann::json::parse(r.out, nullptr, false);
}

size_t robots_lost(const recording::LogReader& log) {
  std::map<int64_t, std::string> topic_of;
  for (const auto& s : log.streams()) topic_of[s.id] = s.topic;
  size_t lost = 0;
  dds::Decoded<qs_msg_RefereeEvent> e;
  log.for_each_of({topics::kRefereeEvent}, [&](const recording::LoggedSample& s) {
    lost += e.decode(s.cdr, s.size) && e->kind == qs_msg_EVENT_ROBOT_LOST;
    return true;
  });
  return lost;
}

}  // namespace

TEST(ProcessesByHand, TheDocumentedCommandsPlayAMatch) {
  const std::vector<std::string> lines = documented_commands();
  ASSERT_EQ(lines.size(), 4u) << "monitor, sim and two robots in docs/processes.md";
  test_support::TempDir dir;
  const std::string log = dir.file("by-hand.db");
  // in the page's order: the monitor, the simulator, then the robots
  ChildProcess monitor("monitor", argv_of(lines[0], log));
  ASSERT_TRUE(eventually(
      [&] { return monitor.output().find("monitor: recording") != std::string::npos; }, 30s))
      << monitor.output();
  ChildProcess sim("sim", argv_of(lines[1], log));
  ChildProcess red("red", argv_of(lines[2], log));
  ChildProcess blue("blue", argv_of(lines[3], log));
  EXPECT_EQ(sim.wait(150s), 0) << sim.output();
  EXPECT_EQ(red.wait(20s), 0) << red.output();
  EXPECT_EQ(blue.wait(20s), 0) << blue.output();
  EXPECT_NE(sim.output().find("hash trail digest 0x"), std::string::npos) << sim.output();
  EXPECT_EQ(monitor.terminate(60s), 0) << monitor.output();

  const recording::LogReader reader(log);
  EXPECT_EQ(reader.match().at(recording::log_format::kKeyComplete), "1");
  const recording::MatchSummary result = recording::match_summary(reader);
  EXPECT_TRUE(result.finished);
  ASSERT_EQ(result.robots.size(), 2u);
  EXPECT_EQ(result.robots[0].robot.name(), "red/1");
  EXPECT_FALSE(result.robots[0].weights.empty()) << "red plays the learning rules by default";
  EXPECT_EQ(result.robots[1].robot.name(), "blue/1");
  EXPECT_EQ(robots_lost(reader), 0u) << "both robots stayed in the match";
  // the recording says which match it was: replay names red's rules from it
  EXPECT_NE(reader.match().at(recording::log_format::kKeyConfig).find("deploy/rules/red.yaml"),
            std::string::npos);
  const nlohmann::json info = json_of({bin("quadsoccer-replay"), "--info", "--json", log});
  ASSERT_TRUE(info.is_object());
  EXPECT_EQ(info["match"]["complete"], "1");
  const nlohmann::json& red_weights = info["result"]["robots"][0]["weights"];
  ASSERT_FALSE(red_weights.empty()) << info.dump();
  EXPECT_EQ(red_weights[0]["rule"], "shoot_when_goal_in_view") << "deploy/rules/red.yaml's first";
  // the quick benchmarks' --json on this recording and on small inputs: one object each
  const std::string build = fs::path(bin("quadsoccer-sim")).parent_path().parent_path().string();
  for (const std::vector<std::string>& bench :
       {std::vector<std::string>{bin("recording_bench"), "--json", "--seeks", "5", log},
        {bin("viewer_bench"), "--json", "--seeks", "5", log},
        {bin("render_bench"), "--json", "--frames", "10"},
        {bin("vision_bench"), "--json", "--frames", "1", "--iterations", "10"},
        {build + "/sim/physics/physics_bench", "--json", "--robots", "2", "--seconds", "0.5"}}) {
    const nlohmann::json figures = json_of(bench);
    EXPECT_TRUE(figures.is_object() && figures.contains("benchmark")) << bench[0];
  }
}
