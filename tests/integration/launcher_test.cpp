// The launcher (./quadsoccer match) keeps a match going when a robot process dies: with
// --respawn it starts the robot again and the referee gives it its body back; either way
// the match ends with exit 1 (degraded) naming the robot.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

#include "common/util/run_summary.hpp"
#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

// The match is played to its end, but a robot was out for a while: exit 1, saying which.
TEST(Launcher, RespawnStartsADeadRobotAgainAndTheMatchEndsDegraded) {
  const std::string match = write_match("respawn", 1, 1, 10, 1, "referee:\n  lost_after_s: 1\n");
  const SummaryFile summary;
  ChildProcess launch("launch", summary.with({bin("quadsoccer-launch"), "--config", match,
                                              "--no-log", "--respawn", "1"}));
  ASSERT_TRUE(
      eventually([&] { return launch.output().find("kick-off") != std::string::npos; }, 60s))
      << launch.output();
  const pid_t red = child_with(launch.pid(), "--team red --number 1");
  ASSERT_GT(red, 0) << launch.output();
  ASSERT_EQ(kill(red, SIGKILL), 0);
  ASSERT_TRUE(eventually(
      [&] { return launch.output().find("robot joined red/1") != std::string::npos; }, 60s))
      << launch.output();
  EXPECT_EQ(launch.wait(120s), 1) << launch.output();
  const std::string out = launch.output();
  EXPECT_NE(out.find("red/1 died (killed by signal Killed); starting it again (1 of 1)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("red/1 was restarted after it died"), std::string::npos) << out;
  // the result and why the match ended degraded: the summary
  const nlohmann::json s = summary.read();
  EXPECT_EQ(s.at("exit_code"), 1) << s.dump();
  EXPECT_EQ(s.at("score"), nlohmann::json({{"red", 0}, {"blue", 0}})) << s.dump();
  EXPECT_EQ(s.at("degraded"), nlohmann::json::array({"red/1 died and was restarted"})) << s.dump();
  ASSERT_EQ(s.at("failed_processes").size(), 1u) << s.dump();
  EXPECT_EQ(s.at("failed_processes")[0].at("process"), "red/1") << s.dump();
  EXPECT_EQ(s.at("failed_processes")[0].at("restarted"), true) << s.dump();
}

TEST(Launcher, WithoutRespawnADeadRobotFailsTheMatchButItStillEnds) {
  const std::string match = write_match("norespawn", 1, 1, 6, 1, "referee:\n  lost_after_s: 1\n");
  const SummaryFile summary;
  ChildProcess launch("launch",
                      summary.with({bin("quadsoccer-launch"), "--config", match, "--no-log"}));
  ASSERT_TRUE(
      eventually([&] { return launch.output().find("kick-off") != std::string::npos; }, 60s))
      << launch.output();
  const pid_t red = child_with(launch.pid(), "--team red --number 1");
  ASSERT_GT(red, 0);
  ASSERT_EQ(kill(red, SIGKILL), 0);
  EXPECT_EQ(launch.wait(120s), 1) << launch.output();
  const std::string out = launch.output();
  EXPECT_NE(out.find("robot lost red/1"), std::string::npos) << out;
  EXPECT_NE(out.find("red/1 failed (killed by signal Killed)"), std::string::npos) << out;
  const nlohmann::json s = summary.read();
  EXPECT_EQ(s.at("exit_code"), 1) << s.dump();
  // both reasons, in the order the launcher learnt them (the process's death or the
  // referee's lost event may come first)
  ASSERT_EQ(s.at("degraded").size(), 2u) << s.dump();
  std::vector<std::string> reasons = s.at("degraded").get<std::vector<std::string>>();
  std::sort(reasons.begin(), reasons.end());
  EXPECT_EQ(reasons[0], "red/1 failed (killed by signal Killed)") << s.dump();
  EXPECT_EQ(reasons[1].rfind("red/1 lost at t ", 0), 0u) << s.dump();
  EXPECT_EQ(s.at("robots")[0].at("robot"), "red/1") << s.dump();
  EXPECT_NE(s.at("robots")[0].at("lost"), "") << s.dump();
}

// --summary: the end-of-run JSON holds what the printed table says, read by a program.
TEST(Launcher, SummaryHoldsTheMatchResult) {
  const std::string dir = "/tmp/qs-itest-" + std::to_string(getpid());
  const std::string log = dir + "-summary.db", summary = dir + "-summary.json";
  std::remove(log.c_str());
  std::remove(summary.c_str());
  const std::string match = write_match("summary", 1, 1, 3, 7);
  ChildProcess launch(
      "launch", {bin("quadsoccer-launch"), "--config", match, "--log", log, "--summary", summary});
  ASSERT_EQ(launch.wait(120s), 0) << launch.output();
  const nlohmann::json s = qs::util::read_run_summary(summary);
  EXPECT_EQ(s["program"], "quadsoccer-launch") << s.dump();
  EXPECT_EQ(s["exit_code"], 0) << s.dump();
  EXPECT_EQ(s["seed"], 7) << s.dump();
  EXPECT_EQ(s["started"], true) << s.dump();
  EXPECT_EQ(s["score"]["red"], 0) << s.dump();
  EXPECT_EQ(s["score"]["blue"], 0) << s.dump();
  EXPECT_NEAR(s["match_time_s"].get<double>(), 3.0, 0.05) << s.dump();
  EXPECT_TRUE(s["failed_processes"].empty()) << s.dump();
  EXPECT_EQ(s["recording"]["path"], log) << s.dump();
  EXPECT_EQ(s["recording"]["complete"], true) << s.dump();
  ASSERT_TRUE(s["robots"].is_array()) << s.dump();
  ASSERT_EQ(s["robots"].size(), 2u) << s.dump();
  EXPECT_EQ(s["robots"][0]["robot"], "red/1") << s.dump();
  EXPECT_EQ(s["robots"][1]["robot"], "blue/1") << s.dump();
  // the digest the simulator printed, as printed
  const std::string digest = s["hash_trail_digest"].get<std::string>();
  EXPECT_NE(launch.output().find("hash trail digest " + digest + " over " +
                                 std::to_string(s["hash_trail_ticks"].get<long long>()) + " ticks"),
            std::string::npos)
      << s.dump() << launch.output();
  EXPECT_EQ(digest.size(), 18u) << digest;
  // every process it started, with the CPU it used and its own summary
  std::map<std::string, nlohmann::json> procs;
  for (const auto& p : s["processes"]) procs[p["process"].get<std::string>()] = p;
  for (const char* name : {"sim", "red/1", "blue/1", "monitor", "launcher"}) {
    ASSERT_TRUE(procs.count(name)) << name << " " << s["processes"].dump();
    EXPECT_GT(procs[name]["cpu_s"].get<double>(), 0.0) << name;
  }
  EXPECT_EQ(procs["red/1"]["kind"], "robot");
  const nlohmann::json& sim = procs["sim"]["summary"];
  ASSERT_TRUE(sim.is_object()) << procs["sim"].dump();
  EXPECT_EQ(sim["hash_trail_digest"], digest);
  for (const char* stage : {"render", "sensor_writes", "wait_commands", "step", "output_writes"})
    EXPECT_GT(sim["stages_us_per_tick"][stage]["mean"].get<double>(), 0.0) << stage;
  EXPECT_GT(sim["physics_us_per_step"]["solver"].get<double>(), 0.0);
  const nlohmann::json& robot = procs["red/1"]["summary"];
  ASSERT_TRUE(robot.is_object()) << procs["red/1"].dump();
  for (const char* stage : {"vision", "strategy", "gait", "dds_writes", "waiting"})
    EXPECT_GT(robot["stages_s"][stage].get<double>(), 0.0) << stage;
  EXPECT_TRUE(procs["monitor"]["summary"].is_object()) << procs["monitor"].dump();
  // bad input: nothing starts, the summary says why
  ChildProcess bad(
      "bad", {bin("quadsoccer-launch"), "--config", "/nonexistent/m.yaml", "--summary", summary});
  ASSERT_EQ(bad.wait(30s), 2) << bad.output();
  const nlohmann::json b = qs::util::read_run_summary(summary);
  EXPECT_EQ(b["exit_code"], 2) << b.dump();
  EXPECT_EQ(b["error"], "/nonexistent/m.yaml: cannot be read") << b.dump();
  std::remove(log.c_str());
  std::remove(summary.c_str());
}
