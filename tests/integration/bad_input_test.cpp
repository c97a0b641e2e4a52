// Bad input gets one clear line naming what is wrong and a non-zero exit before anything
// starts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

struct Result {
  int code;
  std::string output;
};

Result run(const std::vector<std::string>& argv) {
  ChildProcess p("bad", argv);
  const int code = p.wait(20s);
  return {code, p.output()};
}

void expect_one_line_error(const Result& r, const std::string& needle) {
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.code, -1) << "crashed or hung";
  EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/qs-bad-" + std::to_string(getpid()) + "-" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(BadInput, UnknownTeam) {
  expect_one_line_error(run({bin("quadsoccer-robot"), "--team", "green", "--number", "1"}),
                        "unknown team 'green'");
}

TEST(BadInput, RobotNumberOutOfRange) {
  expect_one_line_error(run({bin("quadsoccer-robot"), "--team", "red", "--number", "12"}),
                        "robot number 12 is out of range");
}

TEST(BadInput, DuplicateRobotInMatchFile) {
  const auto f = write("dup.yaml", "teams:\n  red:\n    numbers: [1, 2, 1]\n");
  expect_one_line_error(run({bin("quadsoccer-launch"), "--config", f}), "duplicate robot number 1");
}

TEST(BadInput, MalformedYamlNamesFileAndLine) {
  const auto f = write("broken.yaml", "name: x\nteams: [1, 2\nseed: 3\n");
  expect_one_line_error(run({bin("quadsoccer-launch"), "--config", f}), f + ":");
  expect_one_line_error(run({bin("quadsoccer-sim"), "--match", f}), "malformed YAML");
}

TEST(BadInput, UnknownKeyInMatchFile) {
  const auto f = write("unknown.yaml", "name: x\ndurration: 5\n");
  expect_one_line_error(run({bin("quadsoccer-launch"), "--config", f}), "unknown key 'durration'");
}

TEST(BadInput, UnreadableMatchFile) {
  expect_one_line_error(run({bin("quadsoccer-launch"), "--config", "/nonexistent/m.yaml"}),
                        "/nonexistent/m.yaml: cannot be read");
}

TEST(BadInput, LogPathThatCannotBeWritten) {
  expect_one_line_error(run({bin("quadsoccer-launch"), "--log", "/proc/quadsoccer/m.db"}),
                        "cannot be written");
}

TEST(BadInput, DomainOutOfRange) {
  expect_one_line_error(run({bin("quadsoccer-launch"), "--domain", "500"}),
                        "domain id 500 is out of range");
  expect_one_line_error(
      run({bin("quadsoccer-robot"), "--team", "red", "--number", "1", "--domain", "500"}),
      "domain id 500 is out of range");
}

TEST(BadInput, SimSummaryInAMissingFolder) {
  const Result r = run({bin("quadsoccer-sim"), "--summary", "/nonexistent-qs-folder/sim.json"});
  expect_one_line_error(
      r, "--summary /nonexistent-qs-folder/sim.json: folder /nonexistent-qs-folder does not exist");
  EXPECT_EQ(r.code, 2);
}

TEST(BadInput, GaitTestPivotOnlyWithAnOrbitAndWithinRange) {
  expect_one_line_error(run({bin("quadsoccer-gait-test"), "--gait", "forward", "--pivot", "0.2"}),
                        "--pivot goes with --gait orbit-cw or orbit-ccw, not with --gait forward");
  expect_one_line_error(run({bin("quadsoccer-gait-test"), "--gait", "orbit-ccw", "--pivot", "2"}),
                        "--pivot");
  expect_one_line_error(run({bin("quadsoccer-gait-test"), "--gait", "orbit-left"}),
                        "unknown gait 'orbit-left'");
}

// Every installed program's command line (the list cmake --install installs, paths from
// the build): a flag it does not know is one line on stderr that names the program, exit 2
// (never CLI11's own codes 105-115 or a second "Run with --help" line); --help exits 0 and
// shows the defaults and the log-level flags.
TEST(BadInput, EveryInstalledProgramsBadFlagIsOneLineNamingItAndExitTwo) {
  const std::map<std::string, std::string> spelled = {{"quadsoccer-launch", "quadsoccer match"},
                                                      {"quadsoccer-deploy", "quadsoccer deploy"}};
  std::vector<std::string> programs;
  std::stringstream list(QS_PROGRAM_FILES);
  for (std::string path; std::getline(list, path, ':');) programs.push_back(path);
  ASSERT_GE(programs.size(), 20u) << QS_PROGRAM_FILES;
  for (const std::string& program : programs) {
    const std::string base = std::filesystem::path(program).filename().string();
    const std::string name = spelled.count(base) ? spelled.at(base) : base;
    const Result bad = run({program, "--no-such-flag"});
    EXPECT_EQ(bad.code, 2) << program << ": " << bad.output;
    EXPECT_EQ(std::count(bad.output.begin(), bad.output.end(), '\n'), 1)
        << program << ": " << bad.output;
    EXPECT_EQ(bad.output.rfind(name + ": ", 0), 0u) << program << ": " << bad.output;
    const Result help = run({program, "--help"});
    EXPECT_EQ(help.code, 0) << program << ": " << help.output;
    EXPECT_NE(help.output.find("--help"), std::string::npos) << program << ": " << help.output;
    EXPECT_NE(help.output.find("--quiet"), std::string::npos) << program << ": " << help.output;
    EXPECT_NE(help.output.find("--verbose"), std::string::npos) << program << ": " << help.output;
  }
}
