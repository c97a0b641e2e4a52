// A match that cannot start never plays on degraded. Bad input (a malformed match file, a
// missing or broken file it references, a value out of range, --seed -1) is refused in
// under 1 s with one line and exit 2, before any process starts. A process that dies or is
// not ready before kick-off stops everything at once: exit 2, the culprit named with its
// last lines, no process left running.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "common/testing/test_domain.hpp"
#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

struct Run {
  int code = -1;
  std::string output;
  double seconds = 0;
  std::set<pid_t> children;  // every child of the launcher seen while it ran
};

// Runs the launcher to its end, watching its children every 2 ms.
Run run_launcher(const std::vector<std::string>& args, std::chrono::seconds timeout = 20s) {
  std::vector<std::string> argv = {bin("quadsoccer-launch")};
  argv.insert(argv.end(), args.begin(), args.end());
  Run r;
  const auto t0 = std::chrono::steady_clock::now();
  ChildProcess launch("launch", argv);
  while (launch.running() && std::chrono::steady_clock::now() - t0 < timeout) {
    for (const pid_t c : children_of(launch.pid())) r.children.insert(c);
    std::this_thread::sleep_for(2ms);
  }
  r.code = launch.wait(1s);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.output = launch.output();
  return r;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/qs-fault-" + std::to_string(getpid()) + "-" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const std::string kTeam = "teams:\n  red:\n    numbers: [1]\n    program: stand\n";

// A match file on the test's domain, no recording, with `body` after that.
std::string match_with(const std::string& name, const std::string& body) {
  return write_file(name, "domain: " + std::to_string(qs::test_support::test_domain()) +
                              "\nduration: 2\nlog: ''\n" + body);
}

void expect_refused_up_front(const Run& r, const std::string& needle) {
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_LT(r.seconds, 1.0) << r.output;
  EXPECT_TRUE(r.children.empty()) << r.children.size() << " processes started: " << r.output;
}

pid_t await_child(const ChildProcess& launch, const std::string& needle) {
  pid_t pid = -1;
  eventually([&] { return (pid = child_with(launch.pid(), needle)) > 0; }, 10s);
  return pid;
}

}  // namespace

TEST(StartFault, MalformedMatchFilesAreRefusedBeforeAnythingStarts) {
  const struct {
    const char* what;
    std::string file;
    std::string needle;
  } cases[] = {
      {"truncated", match_with("truncated.yaml", "teams:\n  red:\n    numbers: [1, 2"),
       "malformed YAML"},
      {"wrong type", match_with("type.yaml", "halves: two\n"),
       "key 'halves' = 'two': must be an integer"},
      {"wrong shape", match_with("shape.yaml", "teams: 3\n"), "'teams' must be a map"},
      {"duplicate key", match_with("dup.yaml", "seed: 1\nseed: 2\n"),
       ":5: duplicate key 'seed' (first at line 4)"},
      {"huge", write_file("huge.yaml", "name: x\n#" + std::string(50u << 20, 'x') + "\n"),
       "too large for a configuration file"},
      {"binary",
       write_file("binary.yaml", std::string("\x7f"
                                             "ELF\x02\x01\x01\0\0\0\0\0",
                                             12) +
                                     std::string(4096, '\0')),
       "binary data, not a YAML file"},
      {"a directory", "/tmp", "/tmp: is a directory"},
      {"missing field file", match_with("field.yaml", "field: /nonexistent/field.yaml\n" + kTeam),
       "/nonexistent/field.yaml: cannot be read"},
      {"missing calibration",
       match_with("cal.yaml", "calibration: /nonexistent/cal.yaml\n" + kTeam),
       "/nonexistent/cal.yaml: cannot be read"},
      {"missing rules",
       match_with("rules.yaml",
                  "teams:\n  red:\n    numbers: [1]\n    program: learning\n    rules: "
                  "/nonexistent/r.yaml\n"),
       "/nonexistent/r.yaml: cannot be read"},
      {"camera_every 0", match_with("every.yaml", "monitor:\n  camera_every: 0\n" + kTeam),
       "key 'monitor.camera_every' = '0'"},
      {"start timeout 0", match_with("start.yaml", "timing:\n  start_timeout_s: 0\n" + kTeam),
       "key 'timing.start_timeout_s'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    expect_refused_up_front(run_launcher({"--config", c.file}), c.needle);
  }
  std::remove(cases[4].file.c_str());
}

TEST(StartFault, BadFilesTheMatchReferencesAndBadFlagsAreRefusedBeforeAnythingStarts) {
  const std::string match = match_with("plain.yaml", kTeam);
  expect_refused_up_front(run_launcher({"--config", match, "--seed", "-1"}),
                          "--seed '-1': must be a whole number");
  expect_refused_up_front(run_launcher({"--config", match, "--seed", "1.5"}), "--seed '1.5'");
  expect_refused_up_front(run_launcher({"--config", match, "--on-monitor-loss", "maybe"}),
                          "--on-monitor-loss");
  const std::string field = write_file("dup-field.yaml", "field:\n  length: 2.8\n  length: 3\n");
  expect_refused_up_front(
      run_launcher({"--config", match_with("dupfield.yaml", "field: " + field + "\n" + kTeam)}),
      field + ":3: duplicate key 'length'");
  // saved weights that do not parse: the learning robot would die on them at its start
  const std::string weights = "/tmp/qs-fault-" + std::to_string(getpid()) + "-weights";
  std::filesystem::create_directories(weights);
  std::ofstream(weights + "/red_1.yaml") << "weights: [1, 2\n";
  expect_refused_up_front(
      run_launcher({"--config",
                    match_with("weights.yaml",
                               "teams:\n  red:\n    numbers: [1]\n    program: learning\n"
                               "    rules: deploy/rules/red.yaml\n"),
                    "--weights-dir", weights}),
      weights + "/red_1.yaml:");
  expect_refused_up_front(run_launcher({"--config", match, "--log", "/proc/quadsoccer/m.db"}),
                          "cannot be");
  std::filesystem::remove_all(weights);
}

namespace {

// The launcher's simulator held (SIGSTOP) as soon as it runs, before it can publish a game
// state, so the match cannot start; then red/1 found. Empty pids if that failed.
struct Held {
  pid_t sim = -1, red = -1;
  std::vector<pid_t> children;  // all three
};

Held hold_the_start(const ChildProcess& launch) {
  Held h;
  h.sim = await_child(launch, "quadsoccer-sim");
  if (h.sim <= 0 || kill(h.sim, SIGSTOP) != 0) return {};
  h.red = await_child(launch, "--team red --number 1");
  eventually([&] { return children_of(launch.pid()).size() == 3; }, 10s);
  h.children = children_of(launch.pid());
  EXPECT_EQ(h.children.size(), 3u);
  EXPECT_EQ(launch.output().find("every process ready"), std::string::npos) << launch.output();
  return h;
}

// Seconds until the launcher exits with `code` (20 s at most).
double seconds_to_exit(ChildProcess& launch, int code) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(launch.wait(20s), code) << launch.output();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// A robot held before it hears the game: the simulator's start timeout names it, the
// launcher stops everything.
TEST(StartFault, ARobotNotReadyWithinTheStartTimeoutStopsEverything) {
  const std::string match = write_match("notready", 1, 1, 30, 1, "timing:\n  start_timeout_s: 2\n");
  ChildProcess launch("launch", {bin("quadsoccer-launch"), "--config", match, "--no-log"});
  const Held h = hold_the_start(launch);
  ASSERT_GT(h.red, 0) << launch.output();
  ASSERT_EQ(kill(h.red, SIGSTOP), 0);
  ASSERT_EQ(kill(h.sim, SIGCONT), 0);
  const double s = seconds_to_exit(launch, 2);
  const std::string out = launch.output();
  EXPECT_NE(out.find("quadsoccer match: not ready after 2 s: red/1 (no command writer, no sensor "
                     "reader); stopping "
                     "everything"),
            std::string::npos)
      << out;
  // its last lines follow (held from its start, it may have had nothing to say)
  EXPECT_NE(out.find("\n  [sim] quadsoccer-sim: start timeout: not ready after 2 s: red/1"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("\n  [red/1] "), std::string::npos) << out;
  EXPECT_EQ(out.find("every process ready"), std::string::npos) << out;
  EXPECT_LT(s, 2.0 + 5.0) << out;
  for (const pid_t c : h.children) EXPECT_FALSE(process_running(c)) << c << " still runs";
  std::printf("start timeout 2 s: launcher exit 2 after %.2f s\n", s);
}

// A robot that dies before kick-off.
TEST(StartFault, AChildDyingBeforeKickOffStopsEverythingAtOnce) {
  const std::string match = write_match("early", 1, 1, 30, 1, "timing:\n  start_timeout_s: 20\n");
  ChildProcess launch("launch", {bin("quadsoccer-launch"), "--config", match, "--no-log"});
  const Held h = hold_the_start(launch);
  ASSERT_GT(h.red, 0) << launch.output();
  ASSERT_EQ(kill(h.red, SIGKILL), 0);
  const double s = seconds_to_exit(launch, 2);
  const std::string out = launch.output();
  EXPECT_NE(out.find("quadsoccer match: red/1 failed before kick-off (killed by signal Killed); "
                     "stopping everything"),
            std::string::npos)
      << out;
  EXPECT_LT(s, 5.0) << out;  // at once, far inside the 20 s start timeout
  for (const pid_t c : h.children) EXPECT_FALSE(process_running(c)) << c << " still runs";
  std::printf("robot killed before kick-off: launcher exit 2 after %.2f s\n", s);
}

// The simulator alone, no robot ever comes: it exits 2 naming each one missing.
TEST(StartFault, TheSimulatorsStartTimeoutNamesWhoIsMissing) {
  const std::string match = write_match("simalone", 1, 1, 30, 1);
  ChildProcess sim(
      "sim", {bin("quadsoccer-sim"), "--match", match, "--wait-monitor", "--start-timeout", "1"});
  EXPECT_EQ(sim.wait(30s), 2) << sim.output();
  const std::string out = sim.output();
  EXPECT_NE(
      out.find(
          "quadsoccer-sim: start timeout: not ready after 1 s: red/1 (no command writer, no sensor "
          "reader); blue/1 (no command writer, no sensor reader); monitor (no ground-truth "
          "reader)"),
      std::string::npos)
      << out;
  EXPECT_EQ(out.find("starting anyway"), std::string::npos) << out;
}
