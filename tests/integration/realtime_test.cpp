// A real-time match (SPEC 5): the simulator keeps pace with the wall clock and each robot
// runs the paper's three threads with their priorities (docs/architecture.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <memory>
#include <regex>

#include "common/testing/test_domain.hpp"
#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

TEST(RealTimeMatch, RobotsRunThreeThreadsAndPlayInPaceWithTheClock) {
  const std::string match = "/tmp/qs-itest-" + std::to_string(getpid()) + "-realtime.yaml";
  std::ofstream(match)
      << "name: realtime\nduration: 6\nhalves: 1\nseed: 3\nmode: realtime\ndomain: "
      << qs::test_support::test_domain()
      << "\nteams:\n  red:\n    numbers: [1]\n    program: fixed\n"
         "  blue:\n    numbers: [1]\n    program: fixed\n";
  ChildProcess sim("sim", {bin("quadsoccer-sim"), "--match", match});
  ChildProcess red("red1",
                   {bin("quadsoccer-robot"), "--team", "red", "--number", "1", "--match", match});
  ChildProcess blue("blue1",
                    {bin("quadsoccer-robot"), "--team", "blue", "--number", "1", "--match", match});
  ASSERT_EQ(sim.wait(90s), 0) << sim.output();
  ASSERT_EQ(red.wait(10s), 0) << red.output();
  ASSERT_EQ(blue.wait(10s), 0) << blue.output();

  for (const ChildProcess* r : {&red, &blue}) {
    const std::string out = r->output();
    EXPECT_NE(out.find("joined (real time)"), std::string::npos) << out;
    // locomotion first, then monitoring, vision last; real-time policies where allowed
    if (geteuid() == 0)
      EXPECT_NE(
          out.find("threads: locomotion SCHED_FIFO 20, monitoring SCHED_FIFO 10, vision nice 10"),
          std::string::npos)
          << out;
    else
      EXPECT_NE(out.find("threads: locomotion nice 0 (SCHED_FIFO refused"), std::string::npos)
          << out;
    // the locomotion loop answered (nearly) every tick of the match and reported its timing
    std::smatch m;
    static const std::regex ticks_re("over ([0-9]+) ticks");
    ASSERT_TRUE(std::regex_search(out, m, ticks_re)) << out;
    EXPECT_GT(std::stoi(m[1]), 500) << out;  // 6 s of play plus the kick-off pause at 100 Hz
    EXPECT_NE(out.find("foreign samples 0"), std::string::npos) << out;
  }
  const std::string s = sim.output();
  EXPECT_NE(s.find("match end"), std::string::npos) << s;
  EXPECT_NE(s.find("ticks more than a tick behind the wall clock"), std::string::npos) << s;
  // both robots walked on their own legs
  static const std::regex walked_re("sim: (red|blue)/1: .*walked ([0-9.]+) m");
  int walked = 0;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), walked_re); it != std::sregex_iterator();
       ++it) {
    EXPECT_GT(std::stod((*it)[2]), 0.05) << (*it)[0];
    ++walked;
  }
  EXPECT_EQ(walked, 2) << s;
}
