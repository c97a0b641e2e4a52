// A team library's roles by their own names wherever a role is shown: the examples/my_team
// match (red plays the library's `sweeper`), recorded, then read back the ways a user reads
// it: the launcher's summary, the recording's decoded tables, `replay --info --json` and the
// viewer's state of a tick. Never `team_1`, the name of a library's role without it.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "common/recording/log_reader.hpp"
#include "common/recording/sqlite.hpp"
#include "common/testkit/testkit.hpp"
#include "services/viewer/match_context.hpp"
#include "services/viewer/recording_source.hpp"

using namespace qs;
using namespace std::chrono_literals;

namespace {

// The distinct values of one text column of a decoded table, red robots only.
std::set<std::string> red_roles(const recording::LogReader& log, const std::string& table) {
  recording::sql::Stmt q(log.db(), "SELECT DISTINCT role FROM " + table + " WHERE team = 'red'");
  std::set<std::string> out;
  while (q.step()) out.insert(q.text_at(0));
  return out;
}

}  // namespace

TEST(RoleNames, ATeamLibrarysRolesAreNamedInSummaryRecordingReplayAndViewer) {
  testkit::MatchOptions o;
  o.config = "examples/my_team/match.yaml";
  o.duration = 8;
  testkit::Match match(o);
  ASSERT_EQ(match.wait(240s), 0) << match.output();

  // the launcher's summary (and its table)
  bool summary_sweeper = false;
  const nlohmann::json summary = match.summary();  // kept: a range-for over a temporary dangles
  for (const auto& robot : summary.at("robots"))
    summary_sweeper = summary_sweeper || robot.at("role_seconds").contains("sweeper");
  EXPECT_TRUE(summary_sweeper) << match.summary().dump();

  // the recording's decoded tables: robot_status as the monitor wrote it, robot_role_seconds
  // as `replay --decode` makes it on demand
  const auto decode = test_support::run(
      {testkit::program("quadsoccer-replay"), "--decode", match.recording()}, 120s);
  ASSERT_EQ(decode.exit_code, 0) << decode.out;
  const recording::LogReader log(match.recording());
  for (const char* table : {"robot_status", "robot_role_seconds"}) {
    const std::set<std::string> roles = red_roles(log, table);
    EXPECT_TRUE(roles.count("sweeper")) << table;
    for (const std::string& r : roles) EXPECT_NE(r.rfind("team_", 0), 0u) << table << ": " << r;
  }

  // replay --info --json
  const auto info = test_support::run(
      {testkit::program("quadsoccer-replay"), "--info", match.recording(), "--json"}, 60s,
      test_support::ChildOptions::stderr_apart());
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("\"sweeper\""), std::string::npos) << info.out;
  EXPECT_EQ(info.out.find("\"team_1\""), std::string::npos) << info.out;

  // the viewer's state of the ticks of the recording
  viewer::RecordingSource src(match.recording());
  src.set_context(viewer::context_from_match_text(src.config_text()));
  std::set<std::string> shown;
  for (int64_t tick = src.first_tick(); tick <= src.last_tick(); tick += 20) {
    const nlohmann::json state = src.state_at(tick, 0);
    for (const auto& [robot, status] : state.at("status").items())
      if (robot.rfind("red/", 0) == 0) shown.insert(status.at("role").get<std::string>());
  }
  EXPECT_TRUE(shown.count("sweeper"));
  for (const std::string& r : shown) EXPECT_NE(r.rfind("team_", 0), 0u) << r;
}
