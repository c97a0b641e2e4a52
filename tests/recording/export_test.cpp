// Recordings readable without a decoder, on the recording of a real match (the fixture
// recorded_match): the decoded tables hold what the CDR decoder reads from the same
// samples, the sqlite3 program reads them with a plain query, `replay --export csv` writes
// one CSV per table with a header row, `replay --export mcap` writes a file that Foxglove's
// own MCAP and OMG IDL libraries read back, an older (schema 2) log still reads and gets
// its tables from `replay --decode`, and bad input is one line and exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "common/dds/cdr.hpp"
#include "common/dds/types.hpp"
#include "common/recording/decoded_tables.hpp"
#include "common/recording/log_format.hpp"
#include "common/recording/log_reader.hpp"
#include "common/testing/child_process.hpp"
#include "common/util/game.hpp"
#include "tests/recording/recorded_match.hpp"

using namespace qs;
using namespace qs::recording;
using namespace std::chrono_literals;
using test_support::bin;
using test_support::run;

namespace {

constexpr uint32_t kTick = 300;  // a tick in play (3 s after kick-off)

// The first sample of `topic` for which `pick` holds, decoded; false if none.
template <class T, class Pick>
bool first_sample(const LogReader& log, const char* topic, dds::Decoded<T>& out, Pick pick) {
  bool found = false;
  log.for_each_of({topic}, [&](const LoggedSample& s) {
    found = out.decode(s.cdr, s.size) && pick(*out);
    return !found;
  });
  return found;
}

const char* team(qs_msg_Team t) { return t == qs_msg_TEAM_RED ? "red" : "blue"; }

double yaw_of(const qs_msg_Quaternion& q) {
  return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

int64_t count_rows(const LogReader& log, const std::string& table, const std::string& where = "") {
  sql::Stmt q(log.db(), "SELECT COUNT(*) FROM " + table + (where.empty() ? "" : " WHERE " + where));
  q.step();
  return q.int_at(0);
}

// Lines of a text file.
std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& s, char sep = ',') {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, sep);) out.push_back(f);
  return out;
}

}  // namespace

TEST(DecodedTables, GroundTruthRowsHoldWhatTheDecoderReadsForTheSameTick) {
  const LogReader log(rectest::recorded_match_path());
  dds::Decoded<qs_msg_GroundTruth> gt;
  ASSERT_TRUE(first_sample(log, topics::kGroundTruth, gt,
                           [](const qs_msg_GroundTruth& g) { return g.tick == kTick; }));
  ASSERT_EQ(gt->robots._length, 3u);
  for (uint32_t i = 0; i < gt->robots._length; ++i) {
    const qs_msg_RobotTruth& r = gt->robots._buffer[i];
    sql::Stmt q(log.db(),
                "SELECT match_time_s, x_m, y_m, z_m, yaw_rad, fallen FROM ground_truth "
                "WHERE tick = ? AND team = ? AND number = ?");
    q.bind(1, int64_t{kTick})
        .bind(2, std::string(team(r.robot.team)))
        .bind(3, int64_t{r.robot.number});
    ASSERT_TRUE(q.step()) << team(r.robot.team) << int(r.robot.number);
    EXPECT_EQ(q.real_at(0), gt->match_time);
    EXPECT_EQ(q.real_at(1), r.trunk.position.x);
    EXPECT_EQ(q.real_at(2), r.trunk.position.y);
    EXPECT_EQ(q.real_at(3), r.trunk.position.z);
    EXPECT_DOUBLE_EQ(q.real_at(4), yaw_of(r.trunk.orientation));
    EXPECT_EQ(q.int_at(5), r.fallen ? 1 : 0);
    EXPECT_FALSE(q.step()) << "one row per robot and tick";
  }
  sql::Stmt b(log.db(), "SELECT x_m, y_m, world_hash FROM ball_truth WHERE tick = ?");
  b.bind(1, int64_t{kTick});
  ASSERT_TRUE(b.step());
  EXPECT_EQ(b.real_at(0), gt->ball.position.x);
  EXPECT_EQ(b.real_at(1), gt->ball.position.y);
  char hash[24];
  std::snprintf(hash, sizeof hash, "0x%016llx", static_cast<unsigned long long>(gt->world_hash));
  EXPECT_EQ(b.text_at(2), hash);
}

TEST(DecodedTables, StatusBeliefGameAndVisionRowsHoldTheDecodedValues) {
  const LogReader log(rectest::recorded_match_path());
  dds::Decoded<qs_msg_RobotStatus> st;
  ASSERT_TRUE(first_sample(log, topics::kRobotStatus, st,
                           [](const qs_msg_RobotStatus& s) { return s.tick >= kTick; }));
  sql::Stmt q(log.db(),
              "SELECT role, gait, falls, touches, pose_x_m, pose_sigma_m FROM robot_status "
              "WHERE tick = ? AND team = ? AND number = ?");
  q.bind(1, int64_t{st->tick})
      .bind(2, std::string(team(st->robot.team)))
      .bind(3, int64_t{st->robot.number});
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.text_at(0), role_name(static_cast<size_t>(st->role)));
  EXPECT_FALSE(q.text_at(1).empty());
  EXPECT_EQ(q.int_at(2), st->falls);
  EXPECT_EQ(q.int_at(3), st->touches);
  EXPECT_EQ(q.real_at(4), st->pose_estimate.x);
  EXPECT_EQ(q.real_at(5), static_cast<double>(st->pose_sigma));

  dds::Decoded<qs_msg_RobotBelief> be;
  ASSERT_TRUE(first_sample(log, topics::kRobotBelief, be, [](const qs_msg_RobotBelief& b) {
    return b.ball.known && b.players._length > 0;
  }));
  sql::Stmt bq(log.db(),
               "SELECT ball_x_m, ball_sigma_m, ball_age_s, players FROM robot_belief "
               "WHERE tick = ? AND team = ? AND number = ?");
  bq.bind(1, int64_t{be->tick})
      .bind(2, std::string(team(be->robot.team)))
      .bind(3, int64_t{be->robot.number});
  ASSERT_TRUE(bq.step());
  EXPECT_EQ(bq.real_at(0), be->ball.x);
  EXPECT_EQ(bq.real_at(1), static_cast<double>(be->ball.sigma));
  EXPECT_EQ(bq.real_at(2), static_cast<double>(be->ball.age));
  EXPECT_EQ(bq.int_at(3), be->players._length);
  EXPECT_EQ(
      count_rows(log, "belief_players",
                 "tick = " + std::to_string(be->tick) + " AND team = '" + team(be->robot.team) +
                     "' AND number = " + std::to_string(be->robot.number)),
      be->players._length);

  dds::Decoded<qs_msg_VisionReport> vr;
  ASSERT_TRUE(first_sample(log, topics::kVisionReport, vr,
                           [](const qs_msg_VisionReport& v) { return v.objects._length >= 2; }));
  sql::Stmt vq(
      log.db(),
      "SELECT label, azimuth_rad, distance_m, bbox_x0_px, bbox_y1_px, tick FROM vision_object "
      "WHERE frame = ? AND team = ? AND number = ? ORDER BY object");
  vq.bind(1, int64_t{vr->frame})
      .bind(2, std::string(team(vr->robot.team)))
      .bind(3, int64_t{vr->robot.number});
  const char* labels[] = {"ball",       "beacon",      "goal_yellow", "goal_blue",
                          "player_red", "player_blue", "edge"};
  for (uint32_t i = 0; i < vr->objects._length; ++i) {
    const qs_msg_VisionObject& o = vr->objects._buffer[i];
    ASSERT_TRUE(vq.step()) << i;
    EXPECT_EQ(vq.text_at(0), labels[o.label]);
    EXPECT_EQ(vq.real_at(1), static_cast<double>(o.azimuth));
    EXPECT_EQ(vq.real_at(2), static_cast<double>(o.distance));
    EXPECT_EQ(vq.int_at(3), o.bbox.x0);
    EXPECT_EQ(vq.int_at(4), o.bbox.y1);
    EXPECT_EQ(vq.int_at(5), static_cast<int64_t>(vr->capture_ns / 10'000'000)) << "10 ms ticks";
  }
  EXPECT_FALSE(vq.step());
}

TEST(DecodedTables, EverySampleIsInItsTableAndEnumsAreNamed) {
  const LogReader log(rectest::recorded_match_path());
  std::map<std::string, int64_t> samples;
  for (const auto& p : log.summary()) samples[p.topic] += static_cast<int64_t>(p.samples);
  EXPECT_EQ(count_rows(log, "ball_truth"), samples[topics::kGroundTruth]);
  EXPECT_EQ(count_rows(log, "ground_truth"), 3 * samples[topics::kGroundTruth]);
  EXPECT_EQ(count_rows(log, "robot_status"), samples[topics::kRobotStatus]);
  EXPECT_EQ(count_rows(log, "robot_belief"), samples[topics::kRobotBelief]);
  EXPECT_EQ(count_rows(log, "game_state"), samples[topics::kGameState]);
  EXPECT_EQ(count_rows(log, "referee_event"), samples[topics::kRefereeEvent]);
  EXPECT_EQ(count_rows(log, "vision_report"), samples[topics::kVisionReport]);
  // the 100 Hz per-robot streams and the frames' numbers are exported, not kept in the log
  for (const auto& t : decoded_tables())
    EXPECT_EQ(count_rows(log, "sqlite_master", "name = '" + t.name + "'"), t.in_log ? 1 : 0)
        << t.name;
  EXPECT_GT(count_rows(log, "vision_object"), 0);
  // enums by their names
  EXPECT_GT(count_rows(log, "referee_event", "kind = 'kickoff'"), 0);
  EXPECT_GT(count_rows(log, "game_state", "phase = 'playing' AND clock = 'lockstep'"), 0);
  EXPECT_EQ(count_rows(log, "robot_status", "role LIKE '?%' OR gait LIKE '?%'"), 0);
  EXPECT_GT(count_rows(log, "vision_object", "label = 'beacon'"), 0);
}

TEST(DecodedTables, TheSqlite3ProgramReadsThemWithAPlainQuery) {
  const std::string log = rectest::recorded_match_path();
  const auto r =
      run({"/usr/bin/env", "sqlite3", "-readonly", "-csv", log,
           "SELECT team, number, x_m FROM ground_truth WHERE tick = " + std::to_string(kTick) +
               " ORDER BY team DESC, number"});
  ASSERT_EQ(r.exit_code, 0) << r.out << " (the sqlite3 package: ./quadsoccer installs it)";
  const auto rows = split(r.out, '\n');
  ASSERT_EQ(rows.size(), 3u) << r.out;
  EXPECT_EQ(rows[0].rfind("red,1,", 0), 0u) << r.out;
  EXPECT_EQ(rows[2].rfind("blue,1,", 0), 0u) << r.out;
  const LogReader reader(log);
  sql::Stmt q(reader.db(),
              "SELECT x_m FROM ground_truth WHERE tick = ? AND team = 'red' AND number = 1");
  q.bind(1, int64_t{kTick});
  ASSERT_TRUE(q.step());
  EXPECT_NEAR(std::stod(split(rows[0])[2]), q.real_at(0), 1e-12);
}

TEST(Export, CsvWritesOneFilePerTableWithAHeaderAndTheRowsOfTheLog) {
  const test_support::TempDir dir;
  const std::string out = dir.file("csv");
  const auto r =
      run({bin("quadsoccer-replay"), "--export", "csv", out, rectest::recorded_match_path()}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::set<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(out)) files.insert(e.path().filename());
  EXPECT_EQ(files.size(), decoded_tables().size());
  const auto gt = lines_of(out + "/ground_truth.csv");
  ASSERT_GT(gt.size(), 1u);
  EXPECT_EQ(gt[0].rfind("tick,match_time_s,team,number,x_m,y_m,z_m,yaw_rad,", 0), 0u) << gt[0];
  // the row of red 2 at kTick: the decoder's values, to the last bit
  const LogReader log(rectest::recorded_match_path());
  dds::Decoded<qs_msg_GroundTruth> g;
  ASSERT_TRUE(first_sample(log, topics::kGroundTruth, g,
                           [](const qs_msg_GroundTruth& s) { return s.tick == kTick; }));
  const qs_msg_RobotTruth* red2 = nullptr;
  for (uint32_t i = 0; i < g->robots._length; ++i)
    if (g->robots._buffer[i].robot.team == qs_msg_TEAM_RED &&
        g->robots._buffer[i].robot.number == 2)
      red2 = &g->robots._buffer[i];
  ASSERT_NE(red2, nullptr);
  int found = 0;
  for (const auto& line : gt) {
    const auto f = split(line);
    if (f.size() < 8 || f[0] != std::to_string(kTick) || f[2] != "red" || f[3] != "2") continue;
    ++found;
    EXPECT_EQ(std::stod(f[4]), red2->trunk.position.x);
    EXPECT_EQ(std::stod(f[5]), red2->trunk.position.y);
    EXPECT_EQ(std::stod(f[6]), red2->trunk.position.z);
    EXPECT_DOUBLE_EQ(std::stod(f[7]), yaw_of(red2->trunk.orientation));
  }
  EXPECT_EQ(found, 1);
  EXPECT_EQ(static_cast<int64_t>(gt.size()) - 1, count_rows(log, "ground_truth"));
  std::map<std::string, int64_t> samples;
  for (const auto& p : log.summary()) samples[p.topic] += static_cast<int64_t>(p.samples);
  EXPECT_EQ(static_cast<int64_t>(lines_of(out + "/body_sensors.csv").size()) - 1,
            samples[topics::kBodySensors]);
  EXPECT_EQ(static_cast<int64_t>(lines_of(out + "/joint_command.csv").size()) - 1,
            samples[topics::kJointCommand]);
  const auto events = lines_of(out + "/referee_event.csv");
  ASSERT_GT(events.size(), 1u);
  EXPECT_EQ(events[0], "seq,tick,match_time_s,kind,team,number,detail");
}

TEST(Export, McapReadsBackWithFoxglovesOwnReader) {
  const test_support::TempDir dir;
  const std::string out = dir.file("match.mcap");
  const std::string log_path = rectest::recorded_match_path();
  const auto r = run({bin("quadsoccer-replay"), "--export", "mcap", out, log_path}, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto check = run({"/usr/bin/env", "node",
                          test_support::source_path("tests/tools/mcap_check/check_mcap.cjs"), out},
                         60s, test_support::ChildOptions::stderr_apart());
  ASSERT_EQ(check.exit_code, 0) << check.err << " (node: ./quadsoccer installs nodejs)";
  const nlohmann::json j = nlohmann::json::parse(check.out);
  const LogReader log(log_path);
  const auto streams = log.streams();
  std::set<std::string> types;
  for (const auto& s : streams) types.insert(s.type_name);
  EXPECT_EQ(j["schemas"], types.size());
  ASSERT_EQ(j["channels"].size(), streams.size());
  // per stream: the count and the first and last reception times
  std::map<int64_t, std::tuple<uint64_t, int64_t, int64_t>> per_stream;
  uint64_t total = 0;
  log.for_each([&](const LoggedSample& s) {
    auto& [n, first, last] = per_stream[s.stream];
    if (n++ == 0) first = s.reception_ns;
    last = s.reception_ns;
    ++total;
    return true;
  });
  std::map<std::string, nlohmann::json> by_topic;
  for (const auto& c : j["channels"]) by_topic[c["topic"]] = c;
  for (const auto& s : streams) {
    const std::string topic = s.partition + "/" + s.topic;
    ASSERT_TRUE(by_topic.count(topic)) << topic << " " << j.dump();
    const auto& c = by_topic[topic];
    EXPECT_EQ(c["schema"], s.type_name);
    EXPECT_EQ(c["schema_encoding"], "omgidl");
    EXPECT_EQ(c["message_encoding"], "cdr");
    const auto& [n, first, last] = per_stream[s.id];
    EXPECT_EQ(c["count"], n) << topic;
    EXPECT_EQ(c["first_log_ns"], std::to_string(first)) << topic;
    EXPECT_EQ(c["last_log_ns"], std::to_string(last)) << topic;
  }
  EXPECT_EQ(j["statistics"]["messageCount"], std::to_string(total));
  EXPECT_EQ(j["stream_records"]["Message"], total);
  // the first ground truth, decoded by Foxglove's OMG IDL deserializer from our schema
  dds::Decoded<qs_msg_GroundTruth> g;
  ASSERT_TRUE(
      first_sample(log, topics::kGroundTruth, g, [](const qs_msg_GroundTruth&) { return true; }));
  const auto& m = by_topic["truth/qs_ground_truth"]["first_message"];
  EXPECT_EQ(m["tick"], g->tick) << m.dump().substr(0, 400);
  EXPECT_EQ(m["ball"]["position"]["x"], g->ball.position.x);
  ASSERT_EQ(m["robots"].size(), g->robots._length);
  EXPECT_EQ(m["robots"][0]["trunk"]["position"]["y"], g->robots._buffer[0].trunk.position.y);
}

TEST(Export, ASchema2LogStillReadsAndGetsItsTablesFromDecode) {
  const test_support::TempDir dir;
  const std::string old_log = dir.file("old.db");
  std::filesystem::copy_file(rectest::recorded_match_path(), old_log);
  {  // as a schema 2 monitor wrote it: a row per sample, no decoded tables, no decoded key
    std::vector<std::tuple<int64_t, int64_t, int64_t, std::vector<uint8_t>>> rows;
    LogReader(old_log).for_each([&](const LoggedSample& s) {
      rows.emplace_back(s.stream, s.source_ns, s.reception_ns,
                        std::vector<uint8_t>(s.cdr, s.cdr + s.size));
      return true;
    });
    sql::Db db(old_log, sql::Db::Mode::kReadWrite);
    for (const auto& t : decoded_tables()) db.exec("DROP TABLE IF EXISTS " + t.name);
    db.exec(
        "DROP VIEW stream_samples; DROP TABLE sample_blocks; DROP TABLE sample_tail; "
        "CREATE TABLE sample_data (stream INTEGER NOT NULL, source_ns INTEGER NOT NULL, "
        "reception_ns INTEGER NOT NULL, cdr BLOB NOT NULL); BEGIN;");
    sql::Stmt add(db, "INSERT INTO sample_data VALUES (?, ?, ?, ?)");
    for (const auto& [stream, source, reception, cdr] : rows)
      add.bind(1, stream)
          .bind(2, source)
          .bind(3, reception)
          .bind_blob(4, cdr.data(), cdr.size())
          .run();
    db.exec("COMMIT;");
    db.exec(
        "DELETE FROM match WHERE key = 'decoded'; UPDATE match SET value = '2' WHERE key = "
        "'schema_version'");
  }
  const auto info = run({bin("quadsoccer-replay"), "--info", old_log});
  ASSERT_EQ(info.exit_code, 0) << info.out;
  EXPECT_NE(info.out.find("schema 2"), std::string::npos) << info.out;
  const auto decode = run({bin("quadsoccer-replay"), "--decode", old_log}, 60s);
  ASSERT_EQ(decode.exit_code, 0) << decode.out;
  const LogReader fresh(rectest::recorded_match_path()), old(old_log);
  for (const auto& t : decoded_tables()) {
    if (t.in_log) {
      EXPECT_EQ(count_rows(old, t.name), count_rows(fresh, t.name)) << t.name;
    }
  }
  EXPECT_EQ(old.match().at(log_format::kKeyDecoded), "3");
}

TEST(Export, BadInputIsOneLineAndExitTwo) {
  const test_support::TempDir dir;
  const std::string log = rectest::recorded_match_path();
  std::ofstream(dir.file("plain")) << "not a directory";
  const std::vector<std::vector<std::string>> cases = {
      {"--export", "csv", dir.file("out"), dir.file("missing.db")},
      {"--export", "csv", dir.file("plain") + "/sub", log},
      {"--export", "mcap", dir.file("nodir") + "/sub/x.mcap", log},
      {"--export", "parquet", dir.file("x"), log},
      {"--decode", dir.file("missing.db")},
  };
  for (const auto& args : cases) {
    std::vector<std::string> argv{bin("quadsoccer-replay")};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = run(argv, 30s, test_support::ChildOptions::stderr_apart());
    EXPECT_EQ(r.exit_code, 2) << args[1] << " " << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("quadsoccer-replay: ", 0), 0u) << r.err;
  }
}

// services/robot/strategy/tools/match_report.py decodes the log's CDR samples itself (for
// the play analysis in docs/strategy.md): it reads the recorded match to the end and reports
// every robot, so a change of a recorded type that it does not follow fails here
TEST(MatchReport, ReadsTheRecordedMatchAndReportsEveryRobot) {
  const std::string script =
      test_support::source_dir() + "/services/robot/strategy/tools/match_report.py";
  const auto r =
      run({"/usr/bin/python3", script, rectest::recorded_match_path(), "--events", "--kicks"}, 60s,
          test_support::ChildOptions::stderr_apart());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("truth samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("goals red "), std::string::npos) << r.out;
  for (const char* robot : {"red/1", "red/2", "blue/1"})
    EXPECT_NE(r.out.find(std::string("  ") + robot), std::string::npos) << robot << "\n" << r.out;
  EXPECT_NE(r.out.find("loc err m p50"), std::string::npos) << r.out;
  // --kicks: the kicks read from the statuses, judged on the ground truth, totals per team
  EXPECT_NE(r.out.find("kicks (ground truth)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nred: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nblue: "), std::string::npos) << r.out;
}
