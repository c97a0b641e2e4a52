// Whole matches as separate processes: lockstep reproducibility and a robot killed
// mid-match.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "tests/integration/harness.hpp"

using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

// Runs sim + robots for one match; returns the simulator's summary.
nlohmann::json play(const std::string& match, int red, int blue) {
  const SummaryFile summary;
  ChildProcess sim("sim", summary.with({bin("quadsoccer-sim"), "--match", match}));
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
  return summary.read();
}

// The simulator's summary of one robot ("red/2"); null if it has none.
nlohmann::json robot_in(const nlohmann::json& sim_summary, const std::string& robot) {
  for (const auto& r : sim_summary.at("robots"))
    if (r.at("robot") == robot) return r;
  return nullptr;
}

}  // namespace

TEST(LockstepMatch, SameSeedSameHashOtherSeedOtherHash) {
  // a generous deadline, so that a loaded machine cannot make a robot miss a tick
  const std::string slow_ok = "timing:\n  tick_deadline: 10\n";
  const nlohmann::json a = play(write_match("seed1a", 1, 1, 3, 1, slow_ok), 1, 1);
  const nlohmann::json b = play(write_match("seed1b", 1, 1, 3, 1, slow_ok), 1, 1);
  const nlohmann::json c = play(write_match("seed2", 1, 1, 3, 2, slow_ok), 1, 1);
  ASSERT_EQ(a.at("final_world_hash").get<std::string>().size(), 18u) << a.dump();
  EXPECT_EQ(a.at("final_world_hash"), b.at("final_world_hash"));
  EXPECT_NE(a.at("final_world_hash"), c.at("final_world_hash"));
  for (const auto& r : a.at("robots")) EXPECT_EQ(r.at("missed_ticks"), 0) << a.dump();
}

TEST(LockstepMatch, KilledRobotIsReportedLostAndTheMatchFinishes) {
  // 20 s of play: an idle machine runs this 2 v 1 at 16 times real time, and a 6 s match was
  // then over before the kill, 0.5 s of wall time after the kick-off
  const std::string match = write_match(
      "kill", 2, 1, 20, 1, "referee:\n  lost_after_s: 1\ntiming:\n  tick_deadline: 0.2\n");
  const SummaryFile summary;
  ChildProcess sim("sim", summary.with({bin("quadsoccer-sim"), "--match", match}));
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
  const nlohmann::json s = summary.read();
  EXPECT_EQ(s.at("exit_code"), 0) << s.dump();
  EXPECT_EQ(s.at("robots_lost"), nlohmann::json::array({"red/2"})) << s.dump();
  ASSERT_FALSE(robot_in(s, "red/2").is_null()) << s.dump();
  EXPECT_EQ(robot_in(s, "red/2").at("lost"), true) << s.dump();
  EXPECT_EQ(robot_in(s, "red/1").at("lost"), false) << s.dump();
  EXPECT_EQ(red1.wait(10s), 0);
  EXPECT_EQ(blue1.wait(10s), 0);
}

// Every process restartable: a crashed robot process started again takes its body back.
TEST(LockstepMatch, RestartedRobotRejoinsAndPlaysOn) {
  // 30 s of play: the restarted process must join before the end, and without red/2 an idle
  // machine plays this 2 v 1 at more than 16 times real time
  const std::string match = write_match(
      "restart", 2, 1, 30, 1, "referee:\n  lost_after_s: 1\ntiming:\n  tick_deadline: 0.2\n");
  const SummaryFile summary;
  ChildProcess sim("sim", summary.with({bin("quadsoccer-sim"), "--match", match}));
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
  // alive again at the end: the summary does not call it lost
  const nlohmann::json s = summary.read();
  EXPECT_EQ(s.at("exit_code"), 0) << s.dump();
  EXPECT_TRUE(s.at("robots_lost").empty()) << s.dump();
  ASSERT_FALSE(robot_in(s, "red/2").is_null()) << s.dump();
  EXPECT_EQ(robot_in(s, "red/2").at("lost"), false) << s.dump();
  EXPECT_EQ(red2->wait(10s), 0) << red2->output();
  EXPECT_NE(red2->output().find("foreign samples 0"), std::string::npos) << red2->output();
  EXPECT_EQ(red1.wait(10s), 0);
  EXPECT_EQ(blue1.wait(10s), 0);
}

// The onboard program end to end: six robot processes that see (rendered cameras), walk and choose
// roles by themselves for 60 s of play in lockstep; red's weights change as the paper says.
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

  const SummaryFile summary;
  ChildProcess sim("sim", summary.with({bin("quadsoccer-sim"), "--match", match}));
  std::vector<std::unique_ptr<ChildProcess>> robots;
  std::vector<std::unique_ptr<SummaryFile>> robot_summaries;
  for (const char* team : {"red", "blue"})
    for (int i = 1; i <= 3; ++i) {
      robot_summaries.push_back(std::make_unique<SummaryFile>());
      robots.push_back(std::make_unique<ChildProcess>(
          std::string(team) + std::to_string(i),
          robot_summaries.back()->with({bin("quadsoccer-robot"), "--team", team, "--number",
                                        std::to_string(i), "--match", match})));
    }
  ASSERT_EQ(sim.wait(200s), 0) << sim.output();
  const nlohmann::json s = summary.read();
  // every robot moved (on its own legs: referee placements are not counted)
  ASSERT_EQ(s.at("robots").size(), 6u) << s.dump();
  for (const auto& r : s.at("robots")) {
    EXPECT_GT(r.at("walked_m").get<double>(), 0.1)
        << r.dump();  // a blue wing may mostly wait (the fixed model's case 4)
    EXPECT_EQ(r.at("missed_ticks"), 0) << r.dump();
  }
  int touches = 0;
  bool red_roles_changed = false, weights_changed = false;
  for (size_t i = 0; i < robots.size(); ++i) {
    auto& r = robots[i];
    ASSERT_EQ(r->wait(20s), 0) << r->output();
    touches += robot_summaries[i]->read().at("ball_touches").get<int>();
    // the roles and weights are in the printed learning report only
    const std::string ro = r->output();
    if (ro.find("learning:") != std::string::npos) {
      // at least two roles were played
      const auto roles_at = ro.find("; roles");
      const auto roles_end = ro.find(';', roles_at + 1);
      const std::string roles = ro.substr(roles_at, roles_end - roles_at);
      red_roles_changed = red_roles_changed || std::count(roles.begin(), roles.end(), '%') >= 2;
      // decayed weights all equal 500 (1 - 0.003)^n; a touched rule's gained C on top
      const auto w_at = ro.find("; weights");
      ASSERT_NE(w_at, std::string::npos) << ro;
      // "; weights shoot_when_goal_in_view 457, play_ball_at_feet 457, ... (fresh, ...)"
      const std::string list = ro.substr(w_at + 9, ro.find(" (", w_at) - w_at - 9);
      std::istringstream ws(list);
      std::vector<int> w;
      for (std::string rule, value; ws >> rule >> value;) w.push_back(std::stoi(value));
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
