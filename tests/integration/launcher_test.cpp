// The launcher (./quadsoccer match) keeps a match going when a robot process dies: with
// --respawn it starts the robot again and the referee gives it its body back; either way
// the match ends with exit 1 (degraded) naming the robot.
#include <gtest/gtest.h>
#include <signal.h>

#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

// The match is played to its end, but a robot was out for a while: exit 1, saying which.
TEST(Launcher, RespawnStartsADeadRobotAgainAndTheMatchEndsDegraded) {
  const std::string match = write_match("respawn", 1, 1, 10, 1, "referee:\n  lost_after_s: 1\n");
  ChildProcess launch("launch", {bin("quadsoccer-launch"), "--config", match, "--no-log", "--respawn", "1"});
  ASSERT_TRUE(eventually([&] { return launch.output().find("kick-off") != std::string::npos; }, 60s))
      << launch.output();
  const pid_t red = child_with(launch.pid(), "--team red --number 1");
  ASSERT_GT(red, 0) << launch.output();
  ASSERT_EQ(kill(red, SIGKILL), 0);
  ASSERT_TRUE(eventually([&] { return launch.output().find("robot joined red/1") != std::string::npos; }, 60s))
      << launch.output();
  EXPECT_EQ(launch.wait(120s), 1) << launch.output();
  const std::string out = launch.output();
  EXPECT_NE(out.find("red/1 died (killed by signal Killed); starting it again (1 of 1)"), std::string::npos) << out;
  EXPECT_NE(out.find("red/1 was restarted after it died"), std::string::npos) << out;
  EXPECT_NE(out.find("final: red 0 : 0 blue"), std::string::npos) << out;
  EXPECT_NE(out.find("the match finished degraded: red/1 died and was restarted"),
            std::string::npos)
      << out;
}

TEST(Launcher, WithoutRespawnADeadRobotFailsTheMatchButItStillEnds) {
  const std::string match = write_match("norespawn", 1, 1, 6, 1, "referee:\n  lost_after_s: 1\n");
  ChildProcess launch("launch", {bin("quadsoccer-launch"), "--config", match, "--no-log"});
  ASSERT_TRUE(eventually([&] { return launch.output().find("kick-off") != std::string::npos; }, 60s))
      << launch.output();
  const pid_t red = child_with(launch.pid(), "--team red --number 1");
  ASSERT_GT(red, 0);
  ASSERT_EQ(kill(red, SIGKILL), 0);
  EXPECT_EQ(launch.wait(120s), 1) << launch.output();
  const std::string out = launch.output();
  EXPECT_NE(out.find("robot lost red/1"), std::string::npos) << out;
  EXPECT_NE(out.find("red/1 failed (killed by signal Killed)"), std::string::npos) << out;
  EXPECT_NE(
      out.find(
          "the match finished degraded: red/1 failed (killed by signal Killed); red/1 lost at t "),
      std::string::npos)
      << out;
}
