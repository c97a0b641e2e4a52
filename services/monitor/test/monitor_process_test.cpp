// quadsoccer-monitor as a process: late start, CLI errors, match info, signals.
#include <gtest/gtest.h>

#include <regex>

#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "qs_idl_text.hpp"
#include "services/monitor/test/samples.hpp"
#include "services/monitor/test/test_util.hpp"

using namespace qs;
using namespace qs::monitor;
using namespace qs::recording;
using namespace qs::monitor::test;
using namespace std::chrono_literals;

namespace {

std::vector<std::string> monitor_args(const std::string& log) {
  return {bin("quadsoccer-monitor"),          "--log",         log, "--domain",
          std::to_string(domain().domain_id), "--stats-every", "0"};
}

size_t rows(const std::string& path, const std::string& topic) {
  try {
    sql::Db db(path, sql::Db::Mode::kReadOnly);
    sql::Stmt q(db, "SELECT IFNULL(SUM(samples), 0) FROM stream_samples WHERE topic = ?");
    q.bind(1, topic);
    q.step();
    return static_cast<size_t>(q.int_at(0));
  } catch (const sql::Error&) {
    return 0;  // not created yet
  }
}

}  // namespace

TEST(MonitorProcess, StartedLateStillRecordsTheGameStateAndRecentEvents) {
  TempDir dir;
  const std::string path = dir.file("late.db");
  dds::Participant sim(domain(), "sim");
  dds::Topic<qs_msg_GameState> game_t(sim, topics::kGameState);
  dds::Topic<qs_msg_RefereeEvent> event_t(sim, topics::kRefereeEvent);
  dds::Publisher pub(sim, {topics::kGamePartition});
  dds::Writer<qs_msg_GameState> game(pub, game_t, dds::Qos::state(1));
  dds::Writer<qs_msg_RefereeEvent> events(pub, event_t, dds::Qos::events(64));
  game.write(game_state(5, 99));
  game.write(game_state(42, 99));
  for (uint64_t i = 1; i <= 3; ++i) events.write(referee_event(i));

  // the monitor starts after everything was published
  const SummaryFile summary;
  ChildProcess monitor("monitor", summary.with(monitor_args(path)), ChildOptions::stderr_apart());
  ASSERT_TRUE(game.wait_for_readers(1, 10s)) << monitor.output();
  ASSERT_TRUE(eventually(
      [&] { return rows(path, topics::kRefereeEvent) == 3 && rows(path, topics::kGameState) == 1; },
      10s));
  monitor.signal(SIGTERM);
  const RunResult r = monitor.finish(10s);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  LogReader log(path);
  std::map<int64_t, Stream> streams;
  for (auto& s : log.streams()) streams[s.id] = s;
  std::vector<uint32_t> ticks;
  log.for_each([&](const LoggedSample& s) {
    const Stream& st = streams.at(s.stream);
    if (st.topic == topics::kGameState) {
      EXPECT_EQ(st.partition, "game");
      EXPECT_EQ(st.writer, "sim");
      ticks.push_back(u32_at_12(s.cdr, s.size));
    }
    return true;
  });
  EXPECT_EQ(ticks, std::vector<uint32_t>{42});  // the latest state, as a late joiner gets it
  // no --match-info: the seed comes from the game state
  EXPECT_EQ(log.match().at(log_format::kKeySeed), "99");
  // the end-of-run summary counts every topic, as the report printed
  const nlohmann::json sum = summary.read();
  EXPECT_EQ(sum.at("program"), "quadsoccer-monitor");
  EXPECT_EQ(sum.at("exit_code"), 0);
  EXPECT_EQ(sum.at("recording"), path);
  EXPECT_EQ(sum.at("complete"), true);
  EXPECT_EQ(sum.at("error"), "");
  const auto& topics = sum.at("topics");
  EXPECT_EQ(topics.at(topics::kGameState).at("written"), 1) << sum.dump();
  EXPECT_EQ(topics.at(topics::kRefereeEvent).at("written"), 3) << sum.dump();
  EXPECT_EQ(topics.at(topics::kCameraFrame).at("written"), 0) << sum.dump();
  EXPECT_EQ(sum.at("samples"), 4) << sum.dump();
  EXPECT_EQ(sum.at("losses").at("total"), 0) << sum.dump();
  EXPECT_GT(sum.at("wall_s").get<double>(), 0);
  // and the printed report says the same
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\n  qs_game_state +1\n"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\n  qs_referee_event +3\n"))) << r.out;
}

TEST(MonitorProcess, UnwritableLogPathIsAOneLineErrorBeforeStarting) {
  TempDir dir;
  for (const std::string& bad : {std::string("/proc/qs-no-such-dir/log.db"), dir.file("")}) {
    const auto start = std::chrono::steady_clock::now();
    const SummaryRun run = run_with_summary(monitor_args(bad), 20s, ChildOptions::stderr_apart());
    const RunResult& r = run.result;
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(run.summary.value("exit_code", -1), 2) << run.summary.dump();
    EXPECT_NE(run.summary.value("error", "").find("'" + bad + "'"), std::string::npos)
        << run.summary.dump();
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("'" + bad + "'"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");  // nothing started
    EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  }
}

TEST(MonitorProcess, StoresTheMatchInfoAndStopsAfterItsDuration) {
  TempDir dir;
  const std::string path = dir.file("info.db");
  const std::string text = "{name: test, seed: 77}";
  auto args = monitor_args(path);
  args.insert(args.end(), {"--duration", "0.5", "--match-info", text, "--camera-every", "4"});
  const RunResult r = run_tool(args, 15s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = LogReader(path).match();
  EXPECT_EQ(m.at(log_format::kKeyConfig), text);
  EXPECT_EQ(m.at(log_format::kKeySeed), "77");
  EXPECT_EQ(m.at(log_format::kKeyCameraEvery), "4");
  EXPECT_EQ(m.at(log_format::kKeyIdl), QS_IDL_TEXT);
  EXPECT_EQ(m.at(log_format::kKeySchemaVersion), std::to_string(log_format::kSchemaVersion));
  EXPECT_FALSE(m.at(log_format::kKeyVersion).empty());
  EXPECT_FALSE(m.at(log_format::kKeyStartTime).empty());
  EXPECT_FALSE(m.at(log_format::kKeyEndTime).empty());
}

TEST(MonitorProcess, ReadsMatchInfoFromAFileAndStopsCleanlyOnSigint) {
  TempDir dir;
  const std::string path = dir.file("file.db");
  const std::string match = dir.file("match.yaml");
  const std::string text = "# effective match\nname: t\nseed: 5\n";
  std::ofstream(match) << text;
  auto args = monitor_args(path);
  args.insert(args.end(), {"--match-info", match});
  const SummaryFile summary;
  ChildProcess monitor("monitor", summary.with(args), ChildOptions::stderr_apart());
  // its log line (stderr): the recording is open
  ASSERT_TRUE(
      eventually([&] { return monitor.errors().find("recording") != std::string::npos; }, 10s));
  monitor.signal(SIGINT);
  const RunResult r = monitor.finish(10s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json sum = summary.read();
  EXPECT_EQ(sum.at("exit_code"), 0) << sum.dump();
  EXPECT_EQ(sum.at("complete"), true) << sum.dump();
  EXPECT_EQ(sum.at("samples"), 0) << sum.dump();
  const auto m = LogReader(path).match();
  EXPECT_EQ(m.at(log_format::kKeyConfig), text);
  EXPECT_EQ(m.at(log_format::kKeySeed), "5");

  const RunResult bad =
      run_tool({bin("quadsoccer-monitor"), "--log", dir.file("x.db"), "--match-info",
                "{unclosed: [", "--domain", std::to_string(domain().domain_id)});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(count_lines(bad.err), 1u) << bad.err;
  EXPECT_NE(bad.err.find("--match-info"), std::string::npos) << bad.err;
}
