// Whole matches as separate processes: lockstep reproducibility and a robot killed
// mid-match.
#include <gtest/gtest.h>

#include <memory>
#include <regex>
#include <thread>

#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

std::string final_hash(const std::string& sim_output) {
  std::smatch m;
  static const std::regex re("final world hash (0x[0-9a-f]+)");
  return std::regex_search(sim_output, m, re) ? m[1].str() : "";
}

// Runs sim + robots for one match; returns the simulator's output.
std::string play(const std::string& match, int red, int blue) {
  ChildProcess sim("sim", {bin("quadsoccer-sim"), "--match", match});
  std::vector<std::unique_ptr<ChildProcess>> robots;
  for (int i = 1; i <= red; ++i)
    robots.push_back(std::make_unique<ChildProcess>("red" + std::to_string(i),
        std::vector<std::string>{bin("quadsoccer-robot"), "--team", "red", "--number", std::to_string(i), "--match", match}));
  for (int i = 1; i <= blue; ++i)
    robots.push_back(std::make_unique<ChildProcess>("blue" + std::to_string(i),
        std::vector<std::string>{bin("quadsoccer-robot"), "--team", "blue", "--number", std::to_string(i), "--match", match}));
  EXPECT_EQ(sim.wait(120s), 0) << sim.output();
  for (auto& r : robots) EXPECT_EQ(r->wait(10s), 0) << r->output();
  return sim.output();
}

}  // namespace

TEST(LockstepMatch, SameSeedSameHashOtherSeedOtherHash) {
  const std::string a = play(write_match("seed1a", 1, 1, 3, 1), 1, 1);
  const std::string b = play(write_match("seed1b", 1, 1, 3, 1), 1, 1);
  const std::string c = play(write_match("seed2", 1, 1, 3, 2), 1, 1);
  ASSERT_NE(final_hash(a), "") << a;
  EXPECT_EQ(final_hash(a), final_hash(b));
  EXPECT_NE(final_hash(a), final_hash(c));
  EXPECT_NE(a.find("missed ticks 0"), std::string::npos) << a;
}

TEST(LockstepMatch, KilledRobotIsReportedLostAndTheMatchFinishes) {
  const std::string match = write_match("kill", 2, 1, 6, 1, "referee:\n  lost_after_s: 1\ntiming:\n  tick_deadline: 0.2\n");
  ChildProcess sim("sim", {bin("quadsoccer-sim"), "--match", match});
  ChildProcess red1("red1", {bin("quadsoccer-robot"), "--team", "red", "--number", "1", "--match", match});
  ChildProcess red2("red2", {bin("quadsoccer-robot"), "--team", "red", "--number", "2", "--match", match});
  ChildProcess blue1("blue1", {bin("quadsoccer-robot"), "--team", "blue", "--number", "1", "--match", match});
  ASSERT_TRUE(eventually([&] { return red2.output().find("joined") != std::string::npos; }, 30s));
  ASSERT_TRUE(eventually([&] { return sim.output().find("kick-off") != std::string::npos; }, 30s));
  std::this_thread::sleep_for(500ms);
  red2.kill_hard();
  EXPECT_EQ(sim.wait(120s), 0) << sim.output();
  const std::string out = sim.output();
  EXPECT_NE(out.find("robot lost red/2"), std::string::npos) << out;
  EXPECT_NE(out.find("match end"), std::string::npos) << out;
  EXPECT_NE(out.find("red/2: missed ticks"), std::string::npos);
  EXPECT_EQ(red1.wait(10s), 0);
  EXPECT_EQ(blue1.wait(10s), 0);
}
