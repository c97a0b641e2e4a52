// Whole matches as separate processes: lockstep reproducibility and a robot killed
// mid-match.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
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
    robots.push_back(std::make_unique<ChildProcess>(
        "red" + std::to_string(i),
        std::vector<std::string>{bin("quadsoccer-robot"), "--team", "red", "--number",
                                 std::to_string(i), "--match", match}));
  for (int i = 1; i <= blue; ++i)
    robots.push_back(std::make_unique<ChildProcess>(
        "blue" + std::to_string(i),
        std::vector<std::string>{bin("quadsoccer-robot"), "--team", "blue", "--number",
                                 std::to_string(i), "--match", match}));
  EXPECT_EQ(sim.wait(120s), 0) << sim.output();
  for (auto& r : robots) EXPECT_EQ(r->wait(10s), 0) << r->output();
  return sim.output();
}

}  // namespace

TEST(LockstepMatch, SameSeedSameHashOtherSeedOtherHash) {
  // a generous deadline, so that a loaded machine cannot make a robot miss a tick
  const std::string slow_ok = "timing:\n  tick_deadline: 10\n";
  const std::string a = play(write_match("seed1a", 1, 1, 3, 1, slow_ok), 1, 1);
  const std::string b = play(write_match("seed1b", 1, 1, 3, 1, slow_ok), 1, 1);
  const std::string c = play(write_match("seed2", 1, 1, 3, 2, slow_ok), 1, 1);
  ASSERT_NE(final_hash(a), "") << a;
  EXPECT_EQ(final_hash(a), final_hash(b));
  EXPECT_NE(final_hash(a), final_hash(c));
  EXPECT_NE(a.find("missed ticks 0"), std::string::npos) << a;
}

TEST(LockstepMatch, KilledRobotIsReportedLostAndTheMatchFinishes) {
  const std::string match = write_match(
      "kill", 2, 1, 6, 1, "referee:\n  lost_after_s: 1\ntiming:\n  tick_deadline: 0.2\n");
  ChildProcess sim("sim", {bin("quadsoccer-sim"), "--match", match});
  ChildProcess red1("red1",
                    {bin("quadsoccer-robot"), "--team", "red", "--number", "1", "--match", match});
  ChildProcess red2("red2",
                    {bin("quadsoccer-robot"), "--team", "red", "--number", "2", "--match", match});
  ChildProcess blue1(
      "blue1", {bin("quadsoccer-robot"), "--team", "blue", "--number", "1", "--match", match});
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

// Every process restartable: a crashed robot process started again takes its body back.
TEST(LockstepMatch, RestartedRobotRejoinsAndPlaysOn) {
  const std::string match = write_match(
      "restart", 2, 1, 12, 1, "referee:\n  lost_after_s: 1\ntiming:\n  tick_deadline: 0.2\n");
  ChildProcess sim("sim", {bin("quadsoccer-sim"), "--match", match});
  ChildProcess red1("red1",
                    {bin("quadsoccer-robot"), "--team", "red", "--number", "1", "--match", match});
  auto red2 = std::make_unique<ChildProcess>(
      "red2", std::vector<std::string>{bin("quadsoccer-robot"), "--team", "red", "--number", "2",
                                       "--match", match});
  ChildProcess blue1(
      "blue1", {bin("quadsoccer-robot"), "--team", "blue", "--number", "1", "--match", match});
  ASSERT_TRUE(eventually([&] { return sim.output().find("kick-off") != std::string::npos; }, 30s))
      << sim.output();
  red2->kill_hard();
  ASSERT_TRUE(
      eventually([&] { return sim.output().find("robot lost red/2") != std::string::npos; }, 30s))
      << sim.output();
  red2 = std::make_unique<ChildProcess>(
      "red2b", std::vector<std::string>{bin("quadsoccer-robot"), "--team", "red", "--number", "2",
                                        "--match", match});
  ASSERT_TRUE(
      eventually([&] { return sim.output().find("robot joined red/2") != std::string::npos; }, 30s))
      << sim.output();
  EXPECT_EQ(sim.wait(120s), 0) << sim.output();
  const std::string out = sim.output();
  EXPECT_NE(out.find("match end"), std::string::npos) << out;
  // alive again at the end: the final report does not call it lost
  std::smatch m;
  static const std::regex red2_re("sim: red/2: missed ticks[^\n]*");
  ASSERT_TRUE(std::regex_search(out, m, red2_re)) << out;
  EXPECT_EQ(m[0].str().find(", lost"), std::string::npos) << m[0];
  EXPECT_EQ(red2->wait(10s), 0) << red2->output();
  EXPECT_NE(red2->output().find("foreign samples 0"), std::string::npos) << red2->output();
  EXPECT_EQ(red1.wait(10s), 0);
  EXPECT_EQ(blue1.wait(10s), 0);
}

// SPEC 2 end to end: six robot processes that see (rendered cameras), walk and choose
// roles by themselves for 60 s of play in lockstep; red's weights change as SPEC 2.5 says.
TEST(LockstepMatch, SixAutonomousRobotsMoveTouchTheBallChangeRolesAndLearn) {
  const std::string match =
      write_match("full", 3, 3, 60, 1,
                  // a generous tick deadline: on a loaded machine a late robot would otherwise be
                  // treated as silent for that tick and the seeded match would take another course
                  "learning:\n  C: 120\n  weights_dir: \"\"\ntiming:\n  tick_deadline: 10\n");
  // the robots play their real programs: red learning, blue the fixed model
  std::string text;
  {
    std::ifstream in(match);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  for (std::string::size_type p; (p = text.find("program: stand")) != std::string::npos;)
    text.replace(p, 14, "program: default");
  const auto red_at = text.find("program: default");
  text.insert(text.find('\n', red_at) + 1, "    rules: deploy/rules/red.yaml\n");
  std::ofstream(match) << text << "calibration: deploy/calibration/overhead.yaml\n";

  ChildProcess sim("sim", {bin("quadsoccer-sim"), "--match", match});
  std::vector<std::unique_ptr<ChildProcess>> robots;
  for (const char* team : {"red", "blue"})
    for (int i = 1; i <= 3; ++i)
      robots.push_back(std::make_unique<ChildProcess>(
          std::string(team) + std::to_string(i),
          std::vector<std::string>{bin("quadsoccer-robot"), "--team", team, "--number",
                                   std::to_string(i), "--match", match}));
  ASSERT_EQ(sim.wait(200s), 0) << sim.output();
  const std::string out = sim.output();
  // every robot moved (on its own legs: referee placements are not counted)
  static const std::regex walked_re("sim: (red|blue)/([0-9]): .*walked ([0-9.]+) m");
  int moved = 0;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), walked_re);
       it != std::sregex_iterator(); ++it) {
    EXPECT_GT(std::stod((*it)[3]), 0.1)
        << (*it)[0];  // a blue wing may mostly wait (SPEC 2.5 case 4)
    ++moved;
  }
  EXPECT_EQ(moved, 6) << out;
  EXPECT_NE(out.find("missed ticks 0"), std::string::npos);
  int touches = 0;
  bool red_roles_changed = false, weights_changed = false;
  static const std::regex touches_re("touches ([0-9]+)");
  for (auto& r : robots) {
    ASSERT_EQ(r->wait(20s), 0) << r->output();
    const std::string ro = r->output();
    std::smatch m;
    if (std::regex_search(ro, m, touches_re)) touches += std::stoi(m[1]);
    if (ro.find("learning:") != std::string::npos) {
      // at least two roles were played
      const auto roles_at = ro.find("; roles");
      const auto roles_end = ro.find(';', roles_at + 1);
      const std::string roles = ro.substr(roles_at, roles_end - roles_at);
      red_roles_changed = red_roles_changed || std::count(roles.begin(), roles.end(), '%') >= 2;
      // decayed weights all equal 500 (1 - 0.003)^n; a touched rule's gained C on top
      const auto w_at = ro.find("; weights");
      ASSERT_NE(w_at, std::string::npos) << ro;
      std::istringstream ws(ro.substr(w_at + 9));
      std::vector<int> w;
      for (int v; ws >> v;) w.push_back(v);
      ASSERT_GE(w.size(), 10u) << ro;
      const int lowest = *std::min_element(w.begin(), w.end());
      EXPECT_LT(lowest, 500) << "weights did not decay: " << ro;
      weights_changed = weights_changed || *std::max_element(w.begin(), w.end()) > lowest + 100;
    }
  }
  EXPECT_GT(touches, 0) << "nobody touched the ball";
  EXPECT_TRUE(red_roles_changed);
  EXPECT_TRUE(weights_changed) << "no rule gained C from a touch";
}
