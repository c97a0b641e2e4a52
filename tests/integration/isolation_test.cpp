// The no-communication rule (docs/architecture.md), checked on a running match: robots read only
// their own partition and "game", no robot reader can match another robot's writer, every robot
// gets its own sensors, and the monitor records every robot. A monitor started late still
// receives the current game state.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <memory>
#include <set>
#include <thread>

#include "common/dds/discovery.hpp"
#include "common/testing/test_domain.hpp"
#include "common/util/robot_id.hpp"
#include "tests/integration/harness.hpp"

using namespace qs;
using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

struct Robot {
  std::string team;
  int number;
  std::unique_ptr<ChildProcess> process;
  std::string partition() const { return "robot/" + team + "/" + std::to_string(number); }
};

std::vector<Robot> start_robots(const std::string& match, int red, int blue) {
  std::vector<Robot> robots;
  auto add = [&](const std::string& team, int n) {
    Robot r{team, n, nullptr};
    r.process = std::make_unique<ChildProcess>(
        team + std::to_string(n),
        std::vector<std::string>{bin("quadsoccer-robot"), "--team", team, "--number",
                                 std::to_string(n), "--match", match});
    robots.push_back(std::move(r));
  };
  for (int i = 1; i <= red; ++i) add("red", i);
  for (int i = 1; i <= blue; ++i) add("blue", i);
  return robots;
}

// Rows of `sql` (first column as text).
std::vector<std::string> query(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  std::vector<std::string> rows;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << "cannot open " << db;
    sqlite3_close(h);
    return rows;
  }
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << sqlite3_errmsg(h) << " in " << sql;
  } else {
    while (sqlite3_step(st) == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(st, 0);
      rows.emplace_back(t ? reinterpret_cast<const char*>(t) : "");
    }
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return rows;
}

std::string db_path(const std::string& name) {
  return "/tmp/qs-itest-" + std::to_string(getpid()) + "-" + name + ".db";
}

}  // namespace

TEST(Isolation, RobotsSeeOnlyTheirOwnPartitionAndTheMonitorRecordsAll) {
  const std::string match = write_match("isolation", 2, 2, 4, 1);
  const std::string db = db_path("isolation");
  ChildProcess monitor("monitor",
                       {bin("quadsoccer-monitor"), "--log", db, "--domain",
                        std::to_string(test_support::test_domain()), "--camera-every", "1"});
  ChildProcess sim("sim", {bin("quadsoccer-sim"), "--match", match, "--wait-monitor"});
  auto robots = start_robots(match, 2, 2);
  for (auto& r : robots)
    ASSERT_TRUE(
        eventually([&] { return r.process->output().find("joined") != std::string::npos; }, 30s))
        << r.process->output();

  // audit what discovery shows while the match runs
  dds::DomainConfig dc;
  dc.domain_id = test_support::test_domain();
  dds::Participant auditor(dc, "test/audit");
  dds::Discovery discovery(auditor);
  std::set<std::string> robots_seen;
  ASSERT_TRUE(eventually(
      [&] {
        discovery.refresh();
        robots_seen.clear();
        for (const auto& e : discovery.endpoints())
          if (e.participant.rfind("robot/", 0) == 0 && e.is_reader)
            robots_seen.insert(e.participant);
        return robots_seen.size() == robots.size();
      },
      10s));
  size_t robot_readers = 0;
  for (const auto& r : discovery.endpoints()) {
    if (!r.is_reader || r.participant.rfind("robot/", 0) != 0) continue;
    ++robot_readers;
    for (const auto& p : r.partitions)
      EXPECT_TRUE(p == r.participant || p == "game")
          << r.participant << " reads " << r.topic << " in '" << p << "'";
    EXPECT_FALSE(r.partitions.empty()) << r.participant << " reads the default partition";
    for (const auto& w : discovery.endpoints()) {
      if (w.is_reader || w.topic != r.topic || w.participant == r.participant) continue;
      if (w.participant.rfind("robot/", 0) != 0) continue;
      EXPECT_FALSE(dds::partitions_match(r.partitions, w.partitions))
          << r.participant << "'s reader of " << r.topic << " can match " << w.participant
          << "'s writer";
    }
  }
  EXPECT_GE(robot_readers, robots.size() * 4);

  EXPECT_EQ(sim.wait(60s), 0) << sim.output();
  for (auto& r : robots) {
    ASSERT_EQ(r.process->wait(10s), 0) << r.process->output();
    const std::string out = r.process->output();
    EXPECT_NE(out.find("foreign samples 0"), std::string::npos) << out;
    EXPECT_EQ(out.find("sensor samples 0,"), std::string::npos) << out;
    const auto at = out.find("matched writers [");
    ASSERT_NE(at, std::string::npos) << out;
    const std::string peers = out.substr(at + 17, out.find(']', at) - at - 17);
    std::string rest = peers;
    for (size_t p; (p = rest.find("sim")) != std::string::npos;) rest.erase(p, 3);
    rest.erase(std::remove(rest.begin(), rest.end(), ','), rest.end());
    EXPECT_EQ(rest, "") << r.partition() << " matched writers of [" << peers << "]";
  }
  ASSERT_EQ(monitor.terminate(20s), 0) << monitor.output();
  for (const auto& r : robots) {
    const std::string where = "partition = '" + r.partition() + "'";
    for (const char* topic :
         {"qs_body_sensors", "qs_camera_frame", "qs_joint_command", "qs_robot_status"}) {
      const auto n = query(db, "SELECT IFNULL(SUM(samples), 0) FROM stream_samples WHERE " + where +
                                   " AND topic = '" + topic + "'");
      ASSERT_EQ(n.size(), 1u);
      EXPECT_GT(std::stoi(n[0]), 0) << r.partition() << " has no " << topic << " in the recording";
    }
    // every body-sensor sample in a robot's partition is that robot's
    const auto teams = query(
        db, "SELECT DISTINCT robot_team || '/' || robot_number FROM stream_samples WHERE " + where);
    ASSERT_EQ(teams.size(), 1u);
    EXPECT_EQ("robot/" + teams[0], r.partition());
  }
  EXPECT_FALSE(query(db,
                     "SELECT 1 FROM stream_samples WHERE topic = 'qs_ground_truth' AND partition = "
                     "'truth' LIMIT 1")
                   .empty());
  std::remove(db.c_str());
}

TEST(Isolation, LateMonitorReceivesTheCurrentGameState) {
  const std::string match = write_match("late", 1, 0, 60, 1);
  const std::string db = db_path("late");
  ChildProcess sim("sim", {bin("quadsoccer-sim"), "--match", match});
  auto robots = start_robots(match, 1, 0);
  ASSERT_TRUE(eventually([&] { return sim.output().find("kick-off") != std::string::npos; }, 30s))
      << sim.output();
  std::this_thread::sleep_for(500ms);
  // a reader of game state only, started while the match runs: it must get the state at once
  ChildProcess monitor("monitor", {bin("quadsoccer-monitor"), "--log", db, "--domain",
                                   std::to_string(test_support::test_domain())});
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(sim.running()) << "the match ended before the late monitor was stopped";
  ASSERT_EQ(monitor.terminate(20s), 0) << monitor.output();
  const auto states = query(db,
                            "SELECT IFNULL(SUM(samples), 0) FROM stream_samples WHERE topic = "
                            "'qs_game_state' AND partition = 'game'");
  ASSERT_EQ(states.size(), 1u);
  EXPECT_GT(std::stoi(states[0]), 0);
  const auto status = query(
      db, "SELECT IFNULL(SUM(samples), 0) FROM stream_samples WHERE topic = 'qs_robot_status'");
  EXPECT_GT(std::stoi(status.at(0)), 0);
  std::remove(db.c_str());
}
