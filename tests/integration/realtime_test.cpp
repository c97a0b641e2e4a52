// A real-time match: the simulator keeps pace with the wall clock and each robot
// runs the paper's three threads with their priorities (docs/architecture.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <memory>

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
  const SummaryFile sim_summary, red_summary, blue_summary;
  ChildProcess sim("sim", sim_summary.with({bin("quadsoccer-sim"), "--match", match}));
  ChildProcess red("red1", red_summary.with({bin("quadsoccer-robot"), "--team", "red", "--number",
                                             "1", "--match", match}));
  ChildProcess blue("blue1", blue_summary.with({bin("quadsoccer-robot"), "--team", "blue",
                                                "--number", "1", "--match", match}));
  ASSERT_EQ(sim.wait(90s), 0) << sim.output();
  ASSERT_EQ(red.wait(10s), 0) << red.output();
  ASSERT_EQ(blue.wait(10s), 0) << blue.output();

  for (const auto& [r, summary] :
       {std::pair{&red, &red_summary}, std::pair{&blue, &blue_summary}}) {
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
    const nlohmann::json rs = summary->read();
    EXPECT_EQ(rs.at("lockstep"), false) << rs.dump();
    // 6 s of play plus the kick-off pause at 100 Hz
    EXPECT_GT(rs.at("ticks_acted").get<int>(), 500) << rs.dump();
    EXPECT_NE(out.find("foreign samples 0"), std::string::npos) << out;
  }
  const std::string s = sim.output();
  EXPECT_NE(s.find("match end"), std::string::npos) << s;
  EXPECT_NE(s.find("ticks more than a tick behind the wall clock"), std::string::npos) << s;
  // both robots walked on their own legs
  const nlohmann::json sum = sim_summary.read();
  ASSERT_EQ(sum.at("robots").size(), 2u) << sum.dump();
  for (const auto& r : sum.at("robots"))
    EXPECT_GT(r.at("walked_m").get<double>(), 0.05) << r.dump();
}
