// quadsoccer-robot --summary: the end-of-run JSON a robot writes, read back after a real
// lockstep match (simulator and robots as separate processes, started one by one with the
// test kit) and after a robot stopped before any simulator came.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "common/testkit/testkit.hpp"
#include "common/util/run_summary.hpp"
#include "tests/integration/harness.hpp"

using namespace qs::testkit;
using namespace std::chrono_literals;
using qs::itest::write_match;

namespace {

std::string summary_path(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("qs_robot_summary_" + name + ".json");
  std::filesystem::remove(p);
  return p.string();
}

TEST(RobotSummary, ALockstepMatchReportsWhatTheRobotDid) {
  const std::string match =
      write_match("robot_summary", 1, 1, 3, 5, "timing:\n  tick_deadline: 10\n");
  const std::string red_file = summary_path("red1"), blue_file = summary_path("blue1");
  ChildProcess sim("sim", {program("quadsoccer-sim"), "--match", match});
  ChildProcess red("red1", {program("quadsoccer-robot"), "--team", "red", "--number", "1",
                            "--match", match, "--summary", red_file});
  ChildProcess blue("blue1", {program("quadsoccer-robot"), "--team", "blue", "--number", "1",
                              "--match", match, "--summary", blue_file});
  // ready: both robots joined the simulator's game
  ASSERT_TRUE(wait_for_output(red, "robot/red/1: joined (lockstep)", 60s)) << red.output();
  ASSERT_TRUE(wait_for_output(blue, "robot/blue/1: joined (lockstep)", 60s)) << blue.output();
  ASSERT_EQ(sim.wait(120s), 0) << sim.output();
  ASSERT_EQ(red.wait(10s), 0) << red.output();
  ASSERT_EQ(blue.wait(10s), 0) << blue.output();
  for (const auto& [file, name] : {std::pair{red_file, "red/1"}, std::pair{blue_file, "blue/1"}}) {
    const nlohmann::json s = qs::util::read_run_summary(file);
    EXPECT_EQ(s.at("program"), "quadsoccer-robot");
    EXPECT_EQ(s.at("exit_code"), 0);
    EXPECT_EQ(s.at("robot"), name);
    EXPECT_EQ(s.at("lockstep"), true);
    // 3 s of play at 100 ticks/s, plus the kick-off pause; one camera frame every 6-7 ticks
    const uint64_t ticks = s.at("ticks_acted"), frames = s.at("frames_seen");
    EXPECT_GE(ticks, 300u) << s.dump();
    EXPECT_LT(ticks, 2000u) << s.dump();
    EXPECT_GE(frames * 100, ticks * 10) << s.dump();
    EXPECT_LE(frames * 100, ticks * 20) << s.dump();
    EXPECT_EQ(s.at("frames_refused"), 0) << s.dump();
    EXPECT_EQ(s.at("frames_missing"), 0) << s.dump();
    EXPECT_EQ(s.at("followed_from_seed"), true) << s.dump();
    EXPECT_GE(s.at("ball_contact_ticks").get<uint64_t>(), s.at("ball_touches").get<uint64_t>())
        << s.dump();
    EXPECT_TRUE(s.at("goals").is_number_unsigned());
    EXPECT_GT(s.at("wall_s").get<double>(), 0.0);
    EXPECT_LT(s.at("wall_s").get<double>(), 120.0);
  }
}

TEST(RobotSummary, ARobotStoppedBeforeAnySimulatorSaysItActedNothing) {
  const std::string match = write_match("robot_summary_alone", 1, 0, 3, 5);
  const std::string file = summary_path("alone");
  ChildProcess red("red1", {program("quadsoccer-robot"), "--team", "red", "--number", "1",
                            "--match", match, "--summary", file});
  ASSERT_TRUE(wait_for_output(red, "waiting for the simulator", 30s)) << red.output();
  ASSERT_EQ(red.terminate(10s), 0) << red.output();
  const nlohmann::json s = qs::util::read_run_summary(file);
  EXPECT_EQ(s.at("exit_code"), 0);
  EXPECT_EQ(s.at("robot"), "red/1");
  EXPECT_EQ(s.at("ticks_acted"), 0);
  EXPECT_EQ(s.at("frames_seen"), 0);
  EXPECT_EQ(s.at("followed_from_seed"), false);  // it never played in lockstep
}

}  // namespace
