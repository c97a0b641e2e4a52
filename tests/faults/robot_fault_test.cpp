// A robot process killed (SIGKILL) or stopped (SIGSTOP for 5 s) in a lockstep match: the
// simulator stops waiting for it once its DDS lease runs out, declares it lost after
// lost_after_s of simulated time (ticks, not wall time), the match goes on, and the robot
// takes its body back when it answers again (restarted by --respawn, or continued).
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "common/testing/test_domain.hpp"
#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

uint64_t number_after(const std::string& text, const std::string& prefix) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(prefix + "([0-9]+)")) ? std::stoull(m[1].str()) : 0;
}

// A 2 v 1 lockstep match of the default programs on this test's domain.
std::vector<std::string> launch_args(double duration, const std::vector<std::string>& extra) {
  std::vector<std::string> a{bin("quadsoccer-launch"),
                             "--config",
                             source_path("deploy/matches/default.yaml"),
                             "--red",
                             "2",
                             "--blue",
                             "1",
                             "--duration",
                             std::to_string(duration),
                             "--domain",
                             std::to_string(qs::test_support::test_domain()),
                             "--no-log",
                             "--weights-dir",
                             ""};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

void expect_lost_in_ticks_and_rejoined(const std::string& out) {
  // lost_after_s 2 at a 10 ms tick: exactly 200 missed ticks, whatever the wall clock did
  EXPECT_NE(out.find("robot lost red/2 red/2: no valid command for 2.00 s; limp"),
            std::string::npos)
      << out;
  EXPECT_EQ(number_after(out, "red/2: missed ticks "), 200u) << out;
  const size_t lost = out.find("robot lost red/2");
  const size_t joined = out.find("robot joined red/2", lost == std::string::npos ? 0 : lost);
  EXPECT_NE(joined, std::string::npos) << "red/2 never took its body back\n" << out;
  EXPECT_NE(out.find("match end"), std::string::npos) << out;
  EXPECT_EQ(number_after(out, "red/1: missed ticks "), 0u) << out;
  EXPECT_EQ(number_after(out, "blue/1: missed ticks "), 0u) << out;
}

// Waits for kick-off and a second of play, then sends `sig` to the launcher's red/2;
// returns its pid (-1 if it was not found or the match did not start).
pid_t signal_red2_in_play(ChildProcess& launch, int sig) {
  if (!eventually([&] { return launch.output().find("kick-off") != std::string::npos; }, 60s))
    return -1;
  std::this_thread::sleep_for(1s);
  const pid_t red2 = child_with(launch.pid(), "--team red --number 2");
  if (red2 <= 0 || kill(red2, sig) != 0) return -1;
  return red2;
}

}  // namespace

TEST(RobotFaults, StoppedFiveSecondsIsLostInTicksAndRejoinsWhenContinued) {
  // 90 s of play: a match of three robots runs at about 7x real time, and the robot stopped
  // for 5 s of wall time needs a second or two after it goes on to find the simulator again
  // (40 s of play were over 1 s after it went on, and it never rejoined)
  ChildProcess launch("launch", launch_args(90, {}));
  const pid_t red2 = signal_red2_in_play(launch, SIGSTOP);
  ASSERT_GT(red2, 0) << launch.output();
  const auto stopped = std::chrono::steady_clock::now();
  // the match goes on without it: the lost event arrives long before the 5 s are over
  const bool lost =
      eventually([&] { return launch.output().find("robot lost red/2") != std::string::npos; }, 5s);
  const double to_lost =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped).count();
  std::this_thread::sleep_until(stopped + 5s);
  ASSERT_EQ(kill(red2, SIGCONT), 0);
  EXPECT_TRUE(lost) << launch.output();
  std::cout << "stopped robot declared lost after " << to_lost << " s of wall time\n";
  const int rc = launch.wait(120s);
  const std::string out = launch.output();
  expect_lost_in_ticks_and_rejoined(out);
  // the robot came back and the match finished, degraded: the exit code and last line say so
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("the match finished degraded: red/2"), std::string::npos) << out;
}

// Killed and started again at once (--respawn): the new process joins before the old one's
// lease runs out; the simulator writes the waiting tick's sensors again to the new reader,
// so the match neither stalls for the tick deadline nor loses the robot.
TEST(RobotFaults, KilledAndRespawnedTakesItsBodyBackWithoutAStall) {
  ChildProcess launch("launch", launch_args(12, {"--respawn", "1"}));
  ASSERT_GT(signal_red2_in_play(launch, SIGKILL), 0) << launch.output();
  const int rc = launch.wait(120s);
  const std::string out = launch.output();
  EXPECT_NE(out.find("red/2 died (killed by signal Killed); starting it again (1 of 1)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("match end"), std::string::npos) << out;
  // no tick waited for the 10 s deadline: the restarted robot got the tick's sensors
  EXPECT_EQ(out.find("while its process is alive"), std::string::npos) << out;
  EXPECT_LE(number_after(out, "red/2: missed ticks "), 200u) << out;
  EXPECT_EQ(number_after(out, "red/1: missed ticks "), 0u) << out;
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("the match finished degraded: red/2 died and was restarted"),
            std::string::npos)
      << out;
}

// Killed for good (no respawn): lost after exactly lost_after_s of simulated time.
TEST(RobotFaults, KilledIsLostAfterTwoHundredTicksAndTheMatchFinishes) {
  ChildProcess launch("launch", launch_args(10, {}));
  ASSERT_GT(signal_red2_in_play(launch, SIGKILL), 0) << launch.output();
  const int rc = launch.wait(120s);
  const std::string out = launch.output();
  EXPECT_NE(out.find("robot lost red/2 red/2: no valid command for 2.00 s; limp"),
            std::string::npos)
      << out;
  EXPECT_EQ(number_after(out, "red/2: missed ticks "), 200u) << out;
  EXPECT_NE(out.find("match end"), std::string::npos) << out;
  EXPECT_EQ(rc, 1) << "a robot process died and was not restarted: the exit code must say so\n"
                   << out;
  EXPECT_NE(out.find("the match finished degraded: "), std::string::npos) << out;
}
